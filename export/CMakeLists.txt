graspscope_add_library(export
  src/render_job.cpp)
target_link_libraries(graspscope_export
  PUBLIC graspscope::sessions graspscope::overlays)
