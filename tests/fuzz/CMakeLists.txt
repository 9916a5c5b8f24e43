# Fuzz targets, one per reader of untrusted bytes (NAME_fuzz.cpp). With GRASPSCOPE_FUZZ (clang)
# each is a libFuzzer binary, fuzz_NAME, that `make fuzz` runs (scripts/fuzz); in the normal
# build each is a plain executable, fuzz_replay_NAME, that the test fuzz.NAME.replay runs over the
# target's seed corpus and its crashers (tests/fuzz/NAME/seeds, tests/fuzz/NAME/crashers), so
# that a fixed finding stays fixed without clang.
set(fuzz_targets
  npy npz numeric_file session_yaml scene_yaml intrinsics transform grasps_json qualities_json
  results_json bins_json predictions class_predictions depth_image mesh_header mesh_load
  onnx_inputs serve_requests scene_json)
# What each target reads through: the libraries, and the room whose private header it includes.
set(fuzz_link_npy core)
set(fuzz_link_npz core)
set(fuzz_link_numeric_file core)
set(fuzz_link_session_yaml sessions)
set(fuzz_link_scene_yaml sessions)
set(fuzz_link_intrinsics render)
set(fuzz_link_transform render)
set(fuzz_link_grasps_json sessions)
set(fuzz_link_qualities_json export)
set(fuzz_link_results_json export)
set(fuzz_link_bins_json export)
set(fuzz_link_predictions sessions)
set(fuzz_link_class_predictions export)
set(fuzz_link_depth_image render)
set(fuzz_link_mesh_header render)
set(fuzz_link_mesh_load render)
set(fuzz_link_onnx_inputs sessions)
set(fuzz_link_serve_requests serve)
set(fuzz_link_scene_json export)

if(GRASPSCOPE_FUZZ)
  add_custom_target(fuzz_all)
endif()
foreach(name IN LISTS fuzz_targets)
  set(room ${fuzz_link_${name}})
  if(GRASPSCOPE_FUZZ)
    set(target fuzz_${name})
    add_executable(${target} ${name}_fuzz.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_all ${target})
  else()
    set(target fuzz_replay_${name})
    add_executable(${target} ${name}_fuzz.cpp replay_main.cpp)
    add_test(NAME fuzz.${name}.replay
             COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/${name}/seeds
                     ${CMAKE_CURRENT_SOURCE_DIR}/${name}/crashers)
    set_tests_properties(fuzz.${name}.replay PROPERTIES TIMEOUT 300)
  endif()
  target_link_libraries(${target} PRIVATE graspscope::${room} graspscope_build_flags)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/${room}/src)
  target_compile_definitions(${target} PRIVATE GRASPSCOPE_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endforeach()
