cmake_minimum_required(VERSION 3.25)
project(graspscope VERSION 0.1.0 DESCRIPTION "Headless grasp-quality visualisation and labelling"
        LANGUAGES C CXX)

# C++20 is a usage requirement of the libraries (graspscope_add_library), so that it reaches the
# code of the labs that link them; -std=c++20, not gnu++20.
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build the graspscope libraries as shared libraries" ON)
option(GRASPSCOPE_WERROR "Treat compiler warnings as errors" OFF)
option(GRASPSCOPE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRASPSCOPE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GRASPSCOPE_BUILD_BENCH "Build the benchmark peers in bench/" ON)
# The OpenGL back ends are optional (each where its libraries are found); the ray-cast back end
# on Embree is always built, so graspscope renders on a distribution with neither.
option(GRASPSCOPE_OSMESA "Build the OSMesa back end where libOSMesa is found" ON)
option(GRASPSCOPE_EGL "Build the EGL back end where libEGL and libOpenGL are found" ON)
# libFuzzer targets for every reader of untrusted bytes (tests/fuzz/): clang only, in a build
# folder of its own (make fuzz); the normal build replays their corpora as tests instead.
option(GRASPSCOPE_FUZZ "Build the libFuzzer targets (clang, address and undefined sanitizers)" OFF)

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# Warnings and sanitizers apply to the project's own targets only: never installed or exported.
add_library(graspscope_build_flags INTERFACE)
target_compile_options(graspscope_build_flags INTERFACE -Wall -Wextra
                       $<$<BOOL:${GRASPSCOPE_WERROR}>:-Werror>)
# Link only the libraries a binary uses: PCL's link interface lists every VTK module, and each
# shared library costs start-up time in every process.
target_link_options(graspscope_build_flags INTERFACE -Wl,--as-needed)
if(GRASPSCOPE_SANITIZE)
  target_compile_options(graspscope_build_flags INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer)
  target_link_options(graspscope_build_flags INTERFACE -fsanitize=address,undefined)
endif()
if(GRASPSCOPE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRASPSCOPE_FUZZ=ON needs clang (CMAKE_CXX_COMPILER=clang++-14)")
  endif()
  # Every finding stops the run: an undefined-behaviour report is a crash like any other.
  target_compile_options(graspscope_build_flags INTERFACE
                         -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                         -fno-omit-frame-pointer -g)
  target_link_options(graspscope_build_flags INTERFACE -fsanitize=address,undefined)
endif()

# Every dependency is a Debian 12 package (scripts/install-deps).
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# imgcodecs for a test only: graspscope reads and writes PNG through libpng and cairo, which keeps
# the ~125 libraries of its codecs (GDAL and their own) out of every process.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs photo dnn)
find_package(PNG REQUIRED)
find_package(PCL REQUIRED COMPONENTS common filters io)
find_package(assimp REQUIRED)
find_package(octomap REQUIRED)
find_package(Qhull REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(TBB REQUIRED)
if(GRASPSCOPE_OSMESA)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
endif()
if(GRASPSCOPE_EGL)
  find_package(OpenGL COMPONENTS OpenGL EGL)
endif()
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(MINIZIP REQUIRED IMPORTED_TARGET minizip)
# Debian builds cpp-httplib as a shared library with no CMake config: its pkg-config Cflags define
# the OpenSSL/zlib/brotli macros it was built with, which its header must see alike.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(SQLite3 REQUIRED)

include(cmake/graspscope_library.cmake)
set(GRASPSCOPE_ASSET_DIR ${CMAKE_CURRENT_SOURCE_DIR}/assets)

add_subdirectory(core)
add_subdirectory(render)
add_subdirectory(sessions)
add_subdirectory(overlays)
add_subdirectory(export)
add_subdirectory(serve)
add_subdirectory(batch)
add_subdirectory(app)
add_subdirectory(assets)
if(GRASPSCOPE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GRASPSCOPE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GRASPSCOPE_BUILD_TESTS OR GRASPSCOPE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Installation: executable, libraries, headers, assets and a CMake package config.
install(DIRECTORY assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/graspscope/assets)
include(CMakePackageConfigHelpers)
install(EXPORT graspscopeTargets NAMESPACE graspscope::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/graspscope)
configure_package_config_file(cmake/graspscopeConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/graspscopeConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/graspscope)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/graspscopeConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/graspscopeConfig.cmake
              ${CMAKE_BINARY_DIR}/graspscopeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/graspscope)
