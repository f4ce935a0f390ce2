# Runs a program and passes only when it exits with status 0 AND its output matches a regular expression (ctest's
# PASS_REGULAR_EXPRESSION alone ignores the exit status, so a crash after the matched line would go unseen).
#   cmake -DEXE=program "-DARGS=arg1;arg2" "-DPATTERN=regex" -P run_and_match.cmake
if(NOT DEFINED EXE OR NOT DEFINED PATTERN)
  message(FATAL_ERROR "run_and_match.cmake: EXE and PATTERN are required")
endif()
execute_process(COMMAND "${EXE}" ${ARGS} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
message("${_out}")
if(_err)
  message("stderr:\n${_err}")
endif()
if(NOT _rc STREQUAL "0")
  message(FATAL_ERROR "run_and_match.cmake: '${EXE}' exited with '${_rc}' (expected 0)")
endif()
if(NOT _out MATCHES "${PATTERN}")
  message(FATAL_ERROR "run_and_match.cmake: the output of '${EXE}' does not match '${PATTERN}'")
endif()
