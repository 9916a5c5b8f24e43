graspscope_add_library(serve
  src/access_guard.cpp
  src/run_catalogue.cpp
  src/served_file.cpp
  src/api_request.cpp
  src/dataset_view.cpp
  src/session_api.cpp
  src/dataset_api.cpp
  src/confusion_api.cpp
  src/label_store.cpp
  src/label_api.cpp
  src/label_tables.cpp
  src/viewer_server.cpp)
target_link_libraries(graspscope_serve PUBLIC graspscope::export PRIVATE PkgConfig::HTTPLIB SQLite::SQLite3)
