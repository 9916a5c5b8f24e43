graspscope_add_library(sessions
  src/scene_spec.cpp)
target_link_libraries(graspscope_sessions
  PUBLIC graspscope::render
  PRIVATE yaml-cpp)
