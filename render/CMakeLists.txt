graspscope_add_library(render
  src/triangle_mesh.cpp
  src/primitives.cpp
  src/mesh_header_check.cpp
  src/mesh_io.cpp
  src/mesh_edges.cpp
  src/mass_properties.cpp
  src/convex_hull.cpp
  src/stable_poses.cpp
  src/camera_intrinsics.cpp
  src/rigid_transform.cpp
  src/viewsphere.cpp
  src/scene.cpp
  src/gl_projection.cpp
  src/gl_scene_drawer.cpp
  src/osmesa_renderer.cpp
  src/depth_noise.cpp
  src/point_cloud.cpp
  src/occupancy_map.cpp
  src/mesh_ray_caster.cpp)
target_link_libraries(graspscope_render
  PUBLIC graspscope::core Eigen3::Eigen opencv_core
  PRIVATE opencv_imgproc assimp::assimp Qhull::qhull_r embree PkgConfig::OSMESA ${OCTOMAP_LIBRARIES})
target_include_directories(graspscope_render SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
