# Runs a command and checks its exit code and, optionally, that its output (stdout and
# stderr together) contains a text. Used by facemap_cli_test() in CMakeLists.txt.
#   cmake -DCOMMAND="exe|arg|arg" -DEXPECTED_EXIT=N [-DEXPECTED_OUTPUT=text] -P expect_exit.cmake
string(REPLACE "|" ";" command "${COMMAND}")
execute_process(COMMAND ${command} RESULT_VARIABLE exit_code OUTPUT_VARIABLE out
                ERROR_VARIABLE out)
if(NOT "${exit_code}" STREQUAL "${EXPECTED_EXIT}")
  message(FATAL_ERROR "exit code ${exit_code}, expected ${EXPECTED_EXIT}\n"
                      "command: ${command}\noutput:\n${out}")
endif()
if(DEFINED EXPECTED_OUTPUT AND NOT EXPECTED_OUTPUT STREQUAL "")
  string(FIND "${out}" "${EXPECTED_OUTPUT}" found)
  if(found EQUAL -1)
    message(FATAL_ERROR "output lacks '${EXPECTED_OUTPUT}'\ncommand: ${command}\noutput:\n${out}")
  endif()
endif()
