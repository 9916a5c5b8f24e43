graspscope_add_library(export
  src/frame_files.cpp
  src/render_job.cpp
  src/sample_job.cpp
  src/qualities_file.cpp
  src/score_job.cpp
  src/binning_json.cpp
  src/audit_report.cpp
  src/class_predictions_file.cpp
  src/confusion_json.cpp
  src/confusion_report.cpp
  src/html_page.cpp
  src/session_results_json.cpp
  src/session_folder.cpp
  src/session_report.cpp
  src/saved_session.cpp
  src/session_figures.cpp)
target_link_libraries(graspscope_export
  PUBLIC graspscope::sessions graspscope::overlays)
# Rendering jobs load the OSMesa module at run time; build it with them (the fuzz targets render
# nothing, and their static, non-PIC libraries make no module).
if(NOT GRASPSCOPE_FUZZ)
  add_dependencies(graspscope_export graspscope_osmesa)
endif()
