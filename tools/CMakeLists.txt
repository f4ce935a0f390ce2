# The `loco` command-line tool: one registry of subcommands (tools/loco/cli.hpp), one file per group of
# subcommands; each file registers its commands, so adding a command never edits main.cpp.
file(GLOB _loco_tool_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/loco/*.cpp")
list(SORT _loco_tool_sources)
add_executable(loco_tool ${_loco_tool_sources})
set_target_properties(loco_tool PROPERTIES OUTPUT_NAME loco)
target_link_libraries(loco_tool PRIVATE loco::loco loco_warnings)
target_include_directories(loco_tool PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/loco")
# One translation unit for the whole tool: the command files instantiate the same templates (library, controller,
# builder, foot lock, float and double), so a unity build compiles in about half the CPU time of separate files.
option(LOCO_TOOL_UNITY_BUILD "Compile the loco tool as one translation unit" ON)
if(LOCO_TOOL_UNITY_BUILD)
  set_target_properties(loco_tool PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
endif()


# `loco_demo` (the corridor demo): runs the corridor demo (`loco demo`) into <build>/corridor and prints where the files are.
# Not part of ALL: the `demo` build preset (and so `cmake --workflow --preset demo`) builds it.
add_custom_target(loco_demo
  COMMAND loco_tool demo --out "${CMAKE_BINARY_DIR}/corridor"
  DEPENDS loco_tool
  WORKING_DIRECTORY "${CMAKE_BINARY_DIR}"
  COMMENT "loco demo: corridor scenario -> ${CMAKE_BINARY_DIR}/corridor"
  VERBATIM)
