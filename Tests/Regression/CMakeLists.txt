# Regression tests against stored reference data are added here with the drivers they check.

# Formatting is part of the standard: every C++ file must match the project's .clang-format.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
    add_test(NAME clang-format-check
             COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                     -P ${PROJECT_SOURCE_DIR}/Tools/check-format.cmake)
endif()
