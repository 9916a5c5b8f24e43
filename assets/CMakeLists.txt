# make_assets regenerates assets/meshes/ (committed) from the primitives in render/.
add_executable(make_assets make_assets.cpp)
target_link_libraries(make_assets PRIVATE graspscope::render graspscope_build_flags)
