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
  src/tensor_dataset_reader.cpp
  src/dataset_audit.cpp
  src/grasp_collision.cpp
  src/grasp_quality.cpp
  src/jenks.cpp
  src/quality_bins.cpp
  src/wrench_hull.cpp
  src/ferrari_canny.cpp
  src/robust_epsilon.cpp
  src/analytic_scorer.cpp
  src/predictions_file.cpp
  src/onnx_graph_inputs.cpp
  src/network_scorer.cpp
  src/gaussian_mixture.cpp)
target_link_libraries(graspscope_sessions
  PUBLIC graspscope::render
  PRIVATE yaml-cpp opencv_imgproc opencv_dnn)
