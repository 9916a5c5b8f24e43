find_package(GTest REQUIRED)
include(GoogleTest)

add_library(graspscope_test_support STATIC support/test_support.cpp)
target_include_directories(graspscope_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(graspscope_test_support PUBLIC graspscope::core GTest::gtest)
target_compile_definitions(graspscope_test_support PUBLIC
  GRASPSCOPE_BINARY="$<TARGET_FILE:graspscope>"
  GRASPSCOPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRASPSCOPE_BUILD_DIR="${PROJECT_BINARY_DIR}"
  $<$<BOOL:${GRASPSCOPE_SANITIZE}>:GRASPSCOPE_SANITIZE>)

# One test executable per room; every TEST becomes its own ctest entry.
function(graspscope_add_test_suite room)
  set(target tests_${room})
  add_executable(${target} ${ARGN})
  target_link_libraries(${target} PRIVATE graspscope_test_support GTest::gtest_main
                        graspscope_build_flags)
  gtest_discover_tests(${target} TEST_PREFIX "${room}." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300)
endfunction()

graspscope_add_test_suite(core
  core/error_test.cpp
  core/npy_test.cpp
  core/atomic_file_test.cpp
  core/json_file_test.cpp
  core/random_stream_test.cpp
  core/manifest_test.cpp
  core/progress_test.cpp
  core/parallel_test.cpp
  core/npz_test.cpp
  core/numeric_file_test.cpp
  core/shard_test.cpp)

graspscope_add_test_suite(render
  render/primitives_test.cpp
  render/mass_properties_test.cpp
  render/mesh_orientation_test.cpp
  render/stable_poses_test.cpp
  render/mesh_io_test.cpp
  render/camera_intrinsics_test.cpp
  render/rigid_transform_test.cpp
  render/viewsphere_test.cpp
  render/renderer_test.cpp
  render/depth_noise_test.cpp
  render/point_cloud_test.cpp
  render/flying_pixels_test.cpp
  render/occupancy_map_test.cpp
  render/mesh_ray_caster_test.cpp
  render/depth_image_file_test.cpp
  render/camera_json_test.cpp)
# PCL's readers are the tests' reference for the cloud files, OctoMap's own insertion for the
# occupancy map.
target_link_libraries(tests_render PRIVATE graspscope::render ${PCL_IO_LIBRARIES}
                      ${OCTOMAP_LIBRARIES})
add_dependencies(tests_render graspscope_render ${GRASPSCOPE_RENDER_MODULES})  # make_renderer() loads them
target_include_directories(tests_render SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})

graspscope_add_test_suite(sessions
  sessions/scene_spec_test.cpp
  sessions/grasp2d_test.cpp
  sessions/grasp_json_test.cpp
  sessions/antipodal_sampler_test.cpp
  sessions/uniform_sampler_test.cpp
  sessions/grasp_crop_test.cpp
  sessions/tensor_dataset_test.cpp
  sessions/grasp_collision_test.cpp
  sessions/grasp_quality_test.cpp
  sessions/jenks_test.cpp
  sessions/quality_bins_test.cpp
  sessions/metric_values_test.cpp
  sessions/confusion_metrics_test.cpp
  sessions/dataset_audit_test.cpp
  sessions/wrench_hull_test.cpp
  sessions/ferrari_canny_test.cpp
  sessions/robust_epsilon_test.cpp
  sessions/predictions_file_test.cpp
  sessions/network_scorer_test.cpp
  sessions/gaussian_mixture_test.cpp
  sessions/session_spec_test.cpp
  sessions/cem_test.cpp
  sessions/grasp_function_test.cpp
  sessions/datapoint_filter_test.cpp
  sessions/rater_agreement_test.cpp)
# Qhull is the wrench hull's independent reference.
target_link_libraries(tests_sessions PRIVATE graspscope::sessions Qhull::qhull_r)
# Tests reach their room's private headers (ROOM/src/); nothing outside the room does.
target_include_directories(tests_sessions PRIVATE ${PROJECT_SOURCE_DIR}/sessions/src)
add_dependencies(tests_sessions graspscope_sessions ${GRASPSCOPE_RENDER_MODULES})  # the samplers' and crops' tests render

graspscope_add_test_suite(overlays
  overlays/colormap_test.cpp
  overlays/canvas_test.cpp
  overlays/page_layout_test.cpp
  overlays/chart_test.cpp
  overlays/quality_figure_test.cpp
  overlays/cem_figure_test.cpp
  overlays/grasp_function_figure_test.cpp
  overlays/scale_bar_test.cpp
  overlays/sampling_figure_test.cpp
  overlays/cross_section_figure_test.cpp
  overlays/crop_montage_test.cpp
  overlays/png_file_test.cpp
  overlays/figure_size_test.cpp
  overlays/text_block_test.cpp
  overlays/strip_figure_test.cpp
  overlays/grasp_grid_figure_test.cpp
  overlays/confusion_figure_test.cpp)
target_link_libraries(tests_overlays PRIVATE graspscope::overlays PkgConfig::CAIRO)
target_include_directories(tests_overlays PRIVATE ${PROJECT_SOURCE_DIR}/overlays/src)

graspscope_add_test_suite(export
  export/confusion_json_test.cpp
  export/binning_json_test.cpp
  export/qualities_file_test.cpp
  export/viewer_page_test.cpp
  export/figure_layout_test.cpp
  export/confusion_samples_file_test.cpp)
target_link_libraries(tests_export PRIVATE graspscope::export)
target_include_directories(tests_export PRIVATE ${PROJECT_SOURCE_DIR}/export/src)

graspscope_add_test_suite(app
  app/render_command_test.cpp
  app/bad_input_test.cpp
  app/hostile_input_test.cpp
  app/sample_command_test.cpp
  app/demo_command_test.cpp
  app/epsilon_command_test.cpp
  app/score_command_test.cpp
  app/bins_command_test.cpp
  app/audit_command_test.cpp
  app/audit_merge_test.cpp
  app/confusion_command_test.cpp
  app/run_command_test.cpp
  app/figure_command_test.cpp
  app/install_test.cpp
  app/cli_doc_test.cpp
  app/run_failure_test.cpp
  app/serve_command_test.cpp
  app/labels_command_test.cpp
  app/batch_command_test.cpp)
target_link_libraries(tests_app PRIVATE graspscope::render graspscope::overlays)
add_dependencies(tests_app graspscope ${GRASPSCOPE_RENDER_MODULES})  # the commands that render load them
# The models of assets/models score through `score --model` as a numpy forward pass of their
# ONNX graphs (python3-onnx) does, and assets/sessions/models.yaml names them as trained.
add_test(NAME app.ShippedModels
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/app/shipped_models.py
                 $<TARGET_FILE:graspscope> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.ShippedModels PROPERTIES TIMEOUT 300)
add_test(NAME app.RunKilledPartWay
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/app/run_killed.py
                 $<TARGET_FILE:graspscope> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.RunKilledPartWay PROPERTIES TIMEOUT 300)

add_test(NAME app.StartupLibraries
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/app/startup_libraries.py
                 $<TARGET_FILE:graspscope>)
set_tests_properties(app.StartupLibraries PROPERTIES TIMEOUT 60)

# README.md's figure examples run as written in a folder that holds only the assets, after the
# README's own commands that make their inputs.
add_test(NAME app.ReadmeFigures
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/app/readme_figures.py
                 $<TARGET_FILE:graspscope> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.ReadmeFigures PROPERTIES TIMEOUT 300)

graspscope_add_test_suite(serve
  serve/viewer_server_test.cpp
  serve/label_store_test.cpp)
target_link_libraries(tests_serve PRIVATE graspscope::serve PkgConfig::HTTPLIB opencv_imgcodecs)
target_include_directories(tests_serve PRIVATE ${PROJECT_SOURCE_DIR}/serve/src)
add_dependencies(tests_serve graspscope ${GRASPSCOPE_RENDER_MODULES})  # the suite makes a demo session

# The viewer's page in Debian's headless Chromium (chromium-driver, python3-selenium), started with
# --host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1 among its flags: every view,
# and a report.html opened from file://.
add_test(NAME serve.ViewerInChromium
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/serve/viewer_in_chromium.py
                 $<TARGET_FILE:graspscope>)
set_tests_properties(serve.ViewerInChromium PROPERTIES TIMEOUT 300)
# The session report (report.html of two demos) in the same headless Chromium from file://: its
# contents, the final iteration's grasps of both scorers against results.json, figures at their
# page size enlarged on a click, the same bytes for the same seed and no timings in it.
add_test(NAME export.SessionReportInChromium
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/export/session_report_in_chromium.py
                 $<TARGET_FILE:graspscope>)
set_tests_properties(export.SessionReportInChromium PROPERTIES TIMEOUT 200)
# Acknowledged labels survive a SIGKILL of the server mid-burst, and a store that cannot grow.
add_test(NAME serve.LabelsSurviveAKilledServer
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/serve/label_durability.py
                 $<TARGET_FILE:graspscope>)
set_tests_properties(serve.LabelsSurviveAKilledServer PROPERTIES TIMEOUT 300)

# A real single-node Slurm on 127.0.0.1 (tests/support/slurm_cluster.py, run as the user running
# ctest: root in CI), started once before the tests that need it and stopped by PID after the
# last. A test joins it with graspscope_uses_slurm(TEST...), or, for gtest_discover_tests, with
# PROPERTIES FIXTURES_REQUIRED slurm ENVIRONMENT SLURM_CONF=${GRASPSCOPE_SLURM_CONF}; its python
# scripts use tests/support/slurm_jobs.py. Where Slurm cannot run, slurm.StartCluster fails saying
# why and the tests needing it are not run (they count as failed).
set(GRASPSCOPE_SLURM_DIR ${CMAKE_BINARY_DIR}/slurm)
set(GRASPSCOPE_SLURM_CONF ${GRASPSCOPE_SLURM_DIR}/slurm.conf)
set(slurm_cluster /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/support/slurm_cluster.py)
add_test(NAME slurm.StartCluster COMMAND ${slurm_cluster} start ${GRASPSCOPE_SLURM_DIR})
add_test(NAME slurm.StopCluster COMMAND ${slurm_cluster} stop ${GRASPSCOPE_SLURM_DIR})
set_tests_properties(slurm.StartCluster PROPERTIES FIXTURES_SETUP slurm TIMEOUT 120)
set_tests_properties(slurm.StopCluster PROPERTIES FIXTURES_CLEANUP slurm TIMEOUT 120)
function(graspscope_uses_slurm)
  set_property(TEST ${ARGN} APPEND PROPERTY FIXTURES_REQUIRED slurm)
  set_property(TEST ${ARGN} APPEND PROPERTY ENVIRONMENT SLURM_CONF=${GRASPSCOPE_SLURM_CONF})
endfunction()
# The cluster runs arrays as a cluster does: one file per task, a failing task FAILED with its exit
# code, a cancelled and a killed task, the missing indices resubmitted.
add_test(NAME slurm.ArrayTasksRunFailAndResubmit
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/slurm/array_jobs.py)
set_tests_properties(slurm.ArrayTasksRunFailAndResubmit PROPERTIES TIMEOUT 180)
graspscope_uses_slurm(slurm.ArrayTasksRunFailAndResubmit)

# A batch killed with SIGKILL at random moments, then run again: the same item files as one
# uninterrupted batch, and no item left running.
add_test(NAME batch.KilledAndRerunEndsAsOneRun
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/batch/batch_kill.py
                 $<TARGET_FILE:graspscope> ${PROJECT_SOURCE_DIR})
set_tests_properties(batch.KilledAndRerunEndsAsOneRun PROPERTIES TIMEOUT 300)
# The batch on the single-node Slurm: a 4-shard array and its merge equal to the local batch; a
# task killed mid-run, then the same command again, completes the batch with nothing lost.
add_test(NAME batch.OnSlurmEqualsTheLocalBatch
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/batch/batch_on_slurm.py
                 $<TARGET_FILE:graspscope> ${PROJECT_SOURCE_DIR})
set_tests_properties(batch.OnSlurmEqualsTheLocalBatch PROPERTIES TIMEOUT 600)
graspscope_uses_slurm(batch.OnSlurmEqualsTheLocalBatch)
# The audit's and the confusion's report.html copied alone into an empty folder: no link to a
# file beside it, every figure shown in Debian's headless Chromium from file://, the same bytes for
# the same input.
add_test(NAME export.DatasetReportsAreSelfContainedInChromium
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/export/dataset_reports_in_chromium.py
                 $<TARGET_FILE:graspscope> ${PROJECT_SOURCE_DIR})
set_tests_properties(export.DatasetReportsAreSelfContainedInChromium PROPERTIES TIMEOUT 300)
# A batch's index.html in Debian's headless Chromium from file:// (tests/support/headless_chromium.py,
# --host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1 among its flags): rows, sorting,
# filters, thumbnails, figures and failures.
add_test(NAME batch.PageInChromium
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/batch/batch_page_in_chromium.py
                 $<TARGET_FILE:graspscope> ${PROJECT_SOURCE_DIR})
set_tests_properties(batch.PageInChromium PROPERTIES TIMEOUT 300)
