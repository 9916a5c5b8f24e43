# Benchmark peers of `graspscope render --views`: bench_raw_osmesa, the raw OSMesa lower bound,
# and bench_renderer_loop, graspscope's back ends in the same loop.
# The top-level CMakeLists includes this with add_subdirectory(bench); it also builds stand-alone
# from a project that add_subdirectory's it. The Python peer and the driver script need no build.
# Built where libOSMesa is (it is the OSMesa back end's peer); render_views.sh says when it is
# missing.
if(NOT TARGET PkgConfig::OSMESA)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
endif()

if(TARGET PkgConfig::OSMESA)
  add_executable(bench_raw_osmesa raw_osmesa_loop.cpp)
  target_compile_features(bench_raw_osmesa PRIVATE cxx_std_20)
  target_link_libraries(bench_raw_osmesa PRIVATE PkgConfig::OSMESA)
  if(TARGET graspscope_build_flags)
    target_link_libraries(bench_raw_osmesa PRIVATE graspscope_build_flags)
  endif()
  set_target_properties(bench_raw_osmesa PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# graspscope's back ends in the raw loop's loop (bench/render_views.sh).
if(TARGET graspscope::render)
  add_executable(bench_renderer_loop renderer_loop.cpp)
  target_link_libraries(bench_renderer_loop PRIVATE graspscope::render opencv_core
                        graspscope_build_flags)
  if(GRASPSCOPE_RENDER_MODULES)
    add_dependencies(bench_renderer_loop ${GRASPSCOPE_RENDER_MODULES})
  endif()
  set_target_properties(bench_renderer_loop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# The sampler and crop benchmark of bench/sample_grasps.sh.
if(TARGET graspscope::sessions)
  add_executable(bench_sampler sampler_bench.cpp)
  target_link_libraries(bench_sampler PRIVATE graspscope::sessions opencv_core graspscope_build_flags)
  set_target_properties(bench_sampler PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# The Ferrari-Canny benchmark of bench/epsilon.sh.
if(TARGET graspscope::sessions)
  add_executable(bench_epsilon epsilon_bench.cpp)
  target_link_libraries(bench_epsilon PRIVATE graspscope::sessions graspscope_build_flags)
  set_target_properties(bench_epsilon PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# The in-process exact Jenks timing of bench/jenks.sh; exact_jenks is the sessions room's own (not
# in its public headers).
if(TARGET graspscope::sessions)
  add_executable(bench_jenks jenks_bench.cpp)
  target_include_directories(bench_jenks PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../sessions/src)
  target_link_libraries(bench_jenks PRIVATE graspscope::sessions graspscope_build_flags)
  set_target_properties(bench_jenks PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# The in-process CEM snapshot grid of bench/cem_figure.sh.
if(TARGET graspscope::overlays)
  add_executable(bench_cem_figure cem_figure_bench.cpp)
  target_link_libraries(bench_cem_figure PRIVATE graspscope::overlays graspscope_build_flags)
  set_target_properties(bench_cem_figure PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# Every figure kind of `graspscope figure` in-process, for bench/figures.sh.
if(TARGET graspscope::export)
  add_executable(bench_figures figures_bench.cpp)
  target_link_libraries(bench_figures PRIVATE graspscope::export graspscope_build_flags)
  set_target_properties(bench_figures PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

# The PNG compressors on the figure bench/cem_figure.sh wrote: run_deflate is the overlays room's
# own (not in its public headers), against libdeflate and zlib.
if(TARGET graspscope::overlays)
  find_package(ZLIB REQUIRED)
  add_executable(bench_png_deflate png_deflate_bench.cpp)
  target_include_directories(bench_png_deflate PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../overlays/src)
  target_link_libraries(bench_png_deflate PRIVATE graspscope::overlays PkgConfig::LIBDEFLATE
                        ZLIB::ZLIB graspscope_build_flags)
  set_target_properties(bench_png_deflate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()
