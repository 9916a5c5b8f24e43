graspscope_add_library(sessions
  src/scene_spec.cpp
  src/gripper.cpp
  src/grasp2d.cpp
  src/grasp_json.cpp
  src/depth_window.cpp
  src/antipodal_sampler.cpp
  src/uniform_sampler.cpp
  src/grasp_crop.cpp
  src/tensor_dataset.cpp
  src/grasp_collision.cpp)
target_link_libraries(graspscope_sessions
  PUBLIC graspscope::render
  PRIVATE yaml-cpp opencv_imgproc)
