configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
graspscope_add_library(core
  src/error.cpp
  src/atomic_file.cpp
  src/npy.cpp
  src/npz.cpp
  src/numeric_file.cpp
  src/heap_policy.cpp
  src/json_file.cpp
  src/random_stream.cpp
  src/progress.cpp
  src/parallel.cpp
  src/manifest.cpp
  src/shard.cpp
  src/stable_id.cpp
  src/spelling.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
target_link_libraries(graspscope_core PUBLIC nlohmann_json::nlohmann_json PRIVATE PkgConfig::MINIZIP PkgConfig::LIBDEFLATE TBB::tbb)
