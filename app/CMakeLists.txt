add_executable(graspscope main.cpp asset_dir.cpp scene_options.cpp render_command.cpp sample_command.cpp demo_command.cpp
  schema_options.cpp shared_options.cpp epsilon_command.cpp score_command.cpp
  bins_command.cpp audit_command.cpp confusion_command.cpp session_run.cpp run_command.cpp
  session_command.cpp figure_command.cpp serve_command.cpp labels_command.cpp batch_command.cpp)
target_link_libraries(graspscope PRIVATE graspscope::serve graspscope::batch CLI11::CLI11 graspscope_build_flags)
target_compile_definitions(graspscope PRIVATE GRASPSCOPE_ASSET_DIR="${GRASPSCOPE_ASSET_DIR}")
install(TARGETS graspscope RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
