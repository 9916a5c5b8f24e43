# The viewer's page (export/viewer/) is compiled into the library: `graspscope serve` serves it and
# every report.html embeds it, so nothing is fetched or read from disk at run time.
set(viewer_files ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html
                 ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.css
                 ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js)
string(REPLACE ";" "|" viewer_file_list "${viewer_files}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_files.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/viewer_files.cpp
          -DINCLUDE=graspscope/export/viewer_page.hpp -DNAMESPACE=graspscope::exporting -DFUNCTION=viewer_file "-DFILES=${viewer_file_list}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${viewer_files} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the viewer's page"
  VERBATIM)

graspscope_add_library(export
  ${CMAKE_CURRENT_BINARY_DIR}/viewer_files.cpp
  src/viewer_page.cpp
  src/viewer_data.cpp
  src/confusion_samples_file.cpp
  src/label_shards.cpp
  src/human_labels_file.cpp
  src/frame_files.cpp
  src/render_job.cpp
  src/sample_job.cpp
  src/qualities_file.cpp
  src/score_job.cpp
  src/binning_json.cpp
  src/audit_report.cpp
  src/audit_part.cpp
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
# Rendering jobs load the OpenGL back-end modules at run time; build them with them (the fuzz
# targets render nothing, and their static, non-PIC libraries make no module).
if(GRASPSCOPE_RENDER_MODULES AND NOT GRASPSCOPE_FUZZ)
  add_dependencies(graspscope_export ${GRASPSCOPE_RENDER_MODULES})
endif()
