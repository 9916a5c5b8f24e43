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
  src/depth_noise.cpp
  src/point_cloud.cpp
  src/flying_pixels.cpp
  src/occupancy_map.cpp
  src/mesh_ray_caster.cpp
  src/depth_image_file.cpp
  src/depth_inpaint.cpp)
target_link_libraries(graspscope_render
  PUBLIC graspscope::core Eigen3::Eigen opencv_core
  PRIVATE opencv_imgproc opencv_photo opencv_imgcodecs assimp::assimp Qhull::qhull_r embree ${OCTOMAP_LIBRARIES} ${CMAKE_DL_LIBS}
          # pcl::VoxelGrid is compiled from pcl_filters' templates (point_cloud.cpp), so of PCL only
          # libpcl_common is loaded: no VTK, and start-up stays as it was.
          ${PCL_COMMON_LIBRARIES})
target_include_directories(graspscope_render SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})

# The OSMesa back end as a module beside the library, loaded by make_renderer() on first use:
# Mesa and LLVM add 85 ms to the start of every process that links them.
add_library(graspscope_osmesa MODULE
  src/osmesa_renderer.cpp
  src/gl_scene_drawer.cpp
  src/gl_projection.cpp)
target_link_libraries(graspscope_osmesa PRIVATE graspscope::render PkgConfig::OSMESA opencv_core
                      graspscope_build_flags)
# Only its entry point, graspscope_make_osmesa_renderer (renderer_loader.cpp), is exported.
set_target_properties(graspscope_osmesa PROPERTIES PREFIX "lib" OUTPUT_NAME graspscope_osmesa
                                                   CXX_VISIBILITY_PRESET hidden
                                                   VISIBILITY_INLINES_HIDDEN ON)
install(TARGETS graspscope_osmesa LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
