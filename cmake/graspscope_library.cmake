# graspscope_add_library(ROOM SOURCES...): one library target per room, graspscope::ROOM, with
# headers in ROOM/include/graspscope/ROOM/ and installed alongside the library.
#
# Symbols are hidden unless declared with the room's macro from the generated
# graspscope/ROOM/export.hpp (installed with the headers): GRASPSCOPE_ROOM_API for the public
# headers, GRASPSCOPE_ROOM_INTERNAL for what the room's tests and benchmarks call in its private
# headers (ROOM/src/).
include(GenerateExportHeader)

function(graspscope_add_library room)
  set(target graspscope_${room})
  string(TOUPPER ${room} ROOM)
  add_library(${target} ${ARGN})
  add_library(graspscope::${room} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${room} OUTPUT_NAME graspscope_${room}
                                             VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                             CXX_VISIBILITY_PRESET hidden
                                             VISIBILITY_INLINES_HIDDEN ON)
  set(generated ${CMAKE_CURRENT_BINARY_DIR}/include)
  set(internal_macro
      "// Declarations in the room's private headers (${room}/src/) that its own tests and\n"
      "// benchmarks call: exported like the API, but not part of it.\n"
      "#define GRASPSCOPE_${ROOM}_INTERNAL GRASPSCOPE_${ROOM}_API")
  string(JOIN "" internal_macro ${internal_macro})
  generate_export_header(${target} BASE_NAME graspscope_${room}
                         EXPORT_MACRO_NAME GRASPSCOPE_${ROOM}_API
                         EXPORT_FILE_NAME ${generated}/graspscope/${room}/export.hpp
                         CUSTOM_CONTENT_FROM_VARIABLE internal_macro)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    target_compile_definitions(${target} PUBLIC GRASPSCOPE_${ROOM}_STATIC_DEFINE)
  endif()
  target_include_directories(${target} PUBLIC
                             $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                             $<BUILD_INTERFACE:${generated}>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  # A static library's private links are exported too; the build flags stay in this build.
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:graspscope_build_flags>)
  install(TARGETS ${target} EXPORT graspscopeTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(FILES ${generated}/graspscope/${room}/export.hpp
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/graspscope/${room})
endfunction()
