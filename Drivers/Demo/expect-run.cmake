# Runs COMMAND with ARGUMENTS (separated by '|') and fails unless it exits with EXPECTED_EXIT_CODE,
# its stderr is exactly EXPECTED_STDERR (if given) and its stdout contains EXPECTED_STDOUT (if given).
string(REPLACE "|" ";" arguments "${ARGUMENTS}")
execute_process(COMMAND ${COMMAND} ${arguments} RESULT_VARIABLE status OUTPUT_VARIABLE output
                ERROR_VARIABLE errors)
if(NOT status EQUAL EXPECTED_EXIT_CODE)
    message(FATAL_ERROR "exit code ${status}, expected ${EXPECTED_EXIT_CODE}; stderr: ${errors}")
endif()
if(DEFINED EXPECTED_STDERR AND NOT errors STREQUAL "${EXPECTED_STDERR}\n")
    message(FATAL_ERROR "stderr is\n${errors}\nexpected\n${EXPECTED_STDERR}")
endif()
if(DEFINED EXPECTED_STDOUT)
    string(FIND "${output}" "${EXPECTED_STDOUT}" found)
    if(found EQUAL -1)
        message(FATAL_ERROR "stdout does not contain '${EXPECTED_STDOUT}':\n${output}")
    endif()
endif()
message(STATUS "as expected: exit code ${status}")
