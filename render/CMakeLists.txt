graspscope_add_library(render
  src/triangle_mesh.cpp
  src/primitives.cpp
  src/mesh_header_check.cpp
  src/mesh_io.cpp
  src/mesh_import.cpp
  src/mesh_edges.cpp
  src/mesh_orientation.cpp
  src/mass_properties.cpp
  src/convex_hull.cpp
  src/stable_poses.cpp
  src/camera_intrinsics.cpp
  src/rigid_transform.cpp
  src/camera_json.cpp
  src/viewsphere.cpp
  src/scene.cpp
  src/renderer_loader.cpp
  src/raycast_renderer.cpp
  src/embree_device.cpp
  src/depth_noise.cpp
  src/point_cloud.cpp
  src/flying_pixels.cpp
  src/occupancy_map.cpp
  src/mesh_ray_caster.cpp
  src/depth_image_file.cpp
  src/grey_png.cpp
  src/depth_inpaint.cpp)
target_link_libraries(graspscope_render
  PUBLIC graspscope::core Eigen3::Eigen opencv_core
  PRIVATE opencv_imgproc opencv_photo PNG::PNG assimp::assimp Qhull::qhull_r embree TBB::tbb ${OCTOMAP_LIBRARIES} ${CMAKE_DL_LIBS}
          # pcl::VoxelGrid is compiled from pcl_filters' templates (point_cloud.cpp), so of PCL only
          # libpcl_common is loaded: no VTK, and start-up stays as it was.
          ${PCL_COMMON_LIBRARIES})
target_include_directories(graspscope_render SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})

# Each OpenGL back end is a module beside the library, loaded by make_renderer() on first use:
# Mesa and LLVM add 85 ms to the start of every process that links them, and a machine without
# one of the two libraries still renders with the other. Only each module's entry point,
# graspscope_make_<name>_renderer (renderer_loader.cpp), is exported.
set(render_modules "")
function(graspscope_add_gl_backend name source)
  add_library(graspscope_${name} MODULE ${source} src/gl_scene_drawer.cpp src/gl_projection.cpp)
  target_link_libraries(graspscope_${name} PRIVATE graspscope::render opencv_core opencv_imgproc
                        graspscope_build_flags ${ARGN})
  set_target_properties(graspscope_${name} PROPERTIES PREFIX "lib" OUTPUT_NAME graspscope_${name}
                                                      CXX_VISIBILITY_PRESET hidden
                                                      VISIBILITY_INLINES_HIDDEN ON)
  install(TARGETS graspscope_${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  string(TOUPPER ${name} NAME)
  target_compile_definitions(graspscope_render PRIVATE GRASPSCOPE_HAVE_${NAME})
  list(APPEND render_modules graspscope_${name})
  set(render_modules ${render_modules} PARENT_SCOPE)
endfunction()
if(GRASPSCOPE_OSMESA AND TARGET PkgConfig::OSMESA)
  graspscope_add_gl_backend(osmesa src/osmesa_renderer.cpp PkgConfig::OSMESA)
endif()
if(GRASPSCOPE_EGL AND TARGET OpenGL::OpenGL AND TARGET OpenGL::EGL)
  graspscope_add_gl_backend(egl src/egl_renderer.cpp OpenGL::OpenGL OpenGL::EGL)
endif()
# What the targets that render at run time (the app, the tests) build along with them.
set(GRASPSCOPE_RENDER_MODULES ${render_modules} PARENT_SCOPE)
list(TRANSFORM render_modules REPLACE "^graspscope_" "" OUTPUT_VARIABLE built)
list(JOIN built " " built)
message(STATUS "graspscope render back ends: raycast ${built}")
