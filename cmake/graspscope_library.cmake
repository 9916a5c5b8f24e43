# graspscope_add_library(ROOM SOURCES...): one library target per room, graspscope::ROOM, with
# headers in ROOM/include/graspscope/ROOM/ and installed alongside the library.
function(graspscope_add_library room)
  set(target graspscope_${room})
  add_library(${target} ${ARGN})
  add_library(graspscope::${room} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${room} OUTPUT_NAME graspscope_${room}
                                             VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  target_include_directories(${target} PUBLIC
                             $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  # A static library's private links are exported too; the build flags stay in this build.
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:graspscope_build_flags>)
  install(TARGETS ${target} EXPORT graspscopeTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
