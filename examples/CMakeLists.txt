# The `loco` command-line tool: one registry of subcommands (examples/loco/cli.hpp), one file per group of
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

# Every other examples/<name>/ with a CMakeLists.txt is a small stand-alone example.
file(GLOB _loco_example_dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(_d IN LISTS _loco_example_dirs)
  if(IS_DIRECTORY "${_d}" AND EXISTS "${_d}/CMakeLists.txt")
    add_subdirectory("${_d}")
  endif()
endforeach()

# The examples are run by the tests (labels "examples"): the embed and crowd programs on a library written by
# `loco build --synthetic`. Only in builds that also build the tests.
if(LOCO_BUILD_TESTS)
  # Each example passes only when it exits with 0 and its output matches (tests/support/run_and_match.cmake).
  set(_run_and_match "${PROJECT_SOURCE_DIR}/tests/support/run_and_match.cmake")
  set(_example_lib "${CMAKE_CURRENT_BINARY_DIR}/example_synthetic.loco")
  add_test(NAME examples.synthetic_library COMMAND loco_tool build --synthetic -o "${_example_lib}")
  set_tests_properties(examples.synthetic_library PROPERTIES FIXTURES_SETUP loco_example_library LABELS examples)
  set(_example_lib_float "${CMAKE_CURRENT_BINARY_DIR}/example_synthetic_float.loco")  # the crowd runs in float
  add_test(NAME examples.synthetic_library_float
    COMMAND loco_tool build --synthetic --scalar float -o "${_example_lib_float}")
  set_tests_properties(examples.synthetic_library_float PROPERTIES FIXTURES_SETUP loco_example_library_float
    LABELS examples)
  if(TARGET loco_embed)
    # 600 frames of the joystick loop; the last report line is printed at t = 8 s.
    add_test(NAME examples.embed COMMAND "${CMAKE_COMMAND}" "-DEXE=$<TARGET_FILE:loco_embed>" "-DARGS=${_example_lib}"
      "-DPATTERN=t= 8\\.0 s  pelvis \\([ 0-9.-]+, [ 0-9.-]+, [ 0-9.]+\\)  phase [0-9.]+  [a-z_]+" -P "${_run_and_match}")
    set_tests_properties(examples.embed PROPERTIES FIXTURES_REQUIRED loco_example_library LABELS examples)
  endif()
  if(TARGET loco_crowd_example)
    add_test(NAME examples.crowd COMMAND "${CMAKE_COMMAND}" "-DEXE=$<TARGET_FILE:loco_crowd_example>"
      "-DARGS=${_example_lib_float};--agents;300;--seconds;1;--threads;2"
      "-DPATTERN=300 agents x 60 frames .* M agent-steps/s" -P "${_run_and_match}")
    set_tests_properties(examples.crowd PROPERTIES FIXTURES_REQUIRED loco_example_library_float LABELS examples)
  endif()
endif()
