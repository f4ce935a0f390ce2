# Every examples/<name>/ with a CMakeLists.txt is a small stand-alone example.
file(GLOB _loco_example_dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(_d IN LISTS _loco_example_dirs)
  if(IS_DIRECTORY "${_d}" AND EXISTS "${_d}/CMakeLists.txt")
    add_subdirectory("${_d}")
  endif()
endforeach()

# The examples are run by the tests (labels "examples"): the embed and crowd programs on a library written by
# `loco build --synthetic`. Only in builds that also build the tests and the tool.
if(LOCO_BUILD_TESTS AND TARGET loco_tool)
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
  if(TARGET loco_game_loop)
    # 12 s of a fixed-timestep loop; the capsule reaches the wall; the last line checks the bones and the drift.
    add_test(NAME examples.game_loop COMMAND "${CMAKE_COMMAND}" "-DEXE=$<TARGET_FILE:loco_game_loop>" "-DARGS=${_example_lib}"
      "-DPATTERN=t=12\\.00 s  capsule .* blocked [1-9][0-9.]* s  ticks 720\n[0-9]+ bones, .* all rotations unit quaternions"
      -P "${_run_and_match}")
    set_tests_properties(examples.game_loop PROPERTIES FIXTURES_REQUIRED loco_example_library LABELS examples)
  endif()
  if(TARGET loco_crowd_example)
    add_test(NAME examples.crowd COMMAND "${CMAKE_COMMAND}" "-DEXE=$<TARGET_FILE:loco_crowd_example>"
      "-DARGS=${_example_lib_float};--agents;300;--seconds;1;--threads;2"
      "-DPATTERN=300 agents x 60 frames .* M agent-steps/s" -P "${_run_and_match}")
    set_tests_properties(examples.crowd PROPERTIES FIXTURES_REQUIRED loco_example_library_float LABELS examples)
  endif()
endif()
