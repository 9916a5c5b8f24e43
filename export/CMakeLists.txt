# The viewer's page (export/viewer/) and the batch report's script and style (export/batch_page/)
# are compiled into the library: `graspscope serve` serves the viewer, every report.html embeds it,
# and every batch index.html embeds its own, so nothing is fetched or read from disk at run time.
function(graspscope_embed_files output function header)
  string(REPLACE ";" "|" file_list "${ARGN}")
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${output}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/${output}
            -DINCLUDE=${header} -DNAMESPACE=graspscope::exporting -DFUNCTION=${function} "-DFILES=${file_list}"
            -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
    DEPENDS ${ARGN} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
    COMMENT "Embedding ${output}"
    VERBATIM)
endfunction()
graspscope_embed_files(viewer_files.cpp viewer_file graspscope/export/viewer_page.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html
  ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.css
  ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js)
graspscope_embed_files(batch_page_files.cpp batch_page_file batch_page.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/batch_page/batch.html
  ${CMAKE_CURRENT_SOURCE_DIR}/batch_page/batch.css
  ${CMAKE_CURRENT_SOURCE_DIR}/batch_page/batch.js)

graspscope_add_library(export
  ${CMAKE_CURRENT_BINARY_DIR}/viewer_files.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/batch_page_files.cpp
  src/batch_report.cpp
  src/csv_cell.cpp
  src/viewer_page.cpp
  src/viewer_data.cpp
  src/confusion_samples_file.cpp
  src/label_shards.cpp
  src/human_labels_file.cpp
  src/frame_files.cpp
  src/render_job.cpp
  src/scene_json.cpp
  src/sample_job.cpp
  src/qualities_file.cpp
  src/score_job.cpp
  src/binning_json.cpp
  src/audit_report.cpp
  src/dataset_figures.cpp
  src/audit_part.cpp
  src/class_predictions_file.cpp
  src/confusion_json.cpp
  src/confusion_report.cpp
  src/html_page.cpp
  src/session_results_json.cpp
  src/session_folder.cpp
  src/session_report.cpp
  src/saved_session.cpp
  src/saved_sample.cpp
  src/sampler_edges_file.cpp
  src/session_figures.cpp
  src/qualities_figure.cpp)
target_link_libraries(graspscope_export
  PUBLIC graspscope::sessions graspscope::overlays)
target_include_directories(graspscope_export PRIVATE src)
# Rendering jobs load the OpenGL back-end modules at run time; build them with them (the fuzz
# targets render nothing, and their static, non-PIC libraries make no module).
if(GRASPSCOPE_RENDER_MODULES AND NOT GRASPSCOPE_FUZZ)
  add_dependencies(graspscope_export ${GRASPSCOPE_RENDER_MODULES})
endif()
