# Tests of the Janssen drivers: physical checks on small beds and a regression test against stored
# reference data (see data/README.md for how to regenerate it).
add_executable(janssen-tests JanssenDriverTest.cpp JanssenRegressionTest.cpp JanssenExtremesTest.cpp)
target_link_libraries(janssen-tests PRIVATE JanssenBed janssen_options GTest::gtest GTest::gtest_main)
target_compile_definitions(janssen-tests PRIVATE JANSSEN_REGRESSION_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
if(JANSSEN_NATIVE)
    target_compile_definitions(janssen-tests PRIVATE JANSSEN_NATIVE_BUILD)
endif()
include(GoogleTest)
gtest_discover_tests(janssen-tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Formatting is part of the standard: every C++ file must match the project's .clang-format.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
    add_test(NAME clang-format-check
             COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                     -P ${PROJECT_SOURCE_DIR}/Tools/check-format.cmake)
endif()

# The config-key reference in Documentation must be what the drivers' --help prints today.
add_test(NAME config-reference-is-current
         COMMAND ${CMAKE_COMMAND} -E env bash -c
                 "bash '${PROJECT_SOURCE_DIR}/Tools/generate-config-reference.sh' '${PROJECT_BINARY_DIR}' \"$0\" && diff -u '${PROJECT_SOURCE_DIR}/Documentation/ConfigKeys.md' \"$0\""
                 ${CMAKE_CURRENT_BINARY_DIR}/ConfigKeys.generated.md)

# The tutorial driver MovingTube (Drivers/Tutorials/MovingTube): the sign of the moving-wall effect.
add_executable(moving-tube-tests MovingTubeTest.cpp)
target_include_directories(moving-tube-tests PRIVATE ${PROJECT_SOURCE_DIR}/Drivers/Tutorials/MovingTube)
target_link_libraries(moving-tube-tests PRIVATE JanssenKernel janssen_options GTest::gtest GTest::gtest_main)
gtest_discover_tests(moving-tube-tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
