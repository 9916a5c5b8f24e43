graspscope_add_library(batch
  src/batch_reader.cpp
  src/batch_defaults.cpp
  src/batch_folder.cpp
  src/batch_runner.cpp
  src/batch_summary.cpp
  src/slurm_submission.cpp
  src/child_process.cpp)
target_link_libraries(graspscope_batch PUBLIC graspscope::export PRIVATE yaml-cpp)
