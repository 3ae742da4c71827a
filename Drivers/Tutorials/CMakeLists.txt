# Tutorial drivers: complete experiments written as a user would, each explained step by step in
# Documentation/ (MovingTube: Documentation/WritingADriver.md).
add_executable(MovingTube MovingTube/MovingTube.cpp)
target_include_directories(MovingTube PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/MovingTube)
target_link_libraries(MovingTube PRIVATE JanssenKernel janssen_options)

# The program's command line: --help lists its keys; bad input ends it with one line and exit code 2.
if(JANSSEN_BUILD_TESTS)
    enable_testing()
    set(expect_run ${PROJECT_SOURCE_DIR}/Drivers/Demo/expect-run.cmake)
    add_test(NAME MovingTube-help
             COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:MovingTube> -DARGUMENTS=--help
                     -DEXPECTED_EXIT_CODE=0
                     "-DEXPECTED_STDOUT=tube.wall_velocity = 0.001 m/s"
                     -P ${expect_run})
    add_test(NAME MovingTube-refuses-a-value-outside-its-range
             COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:MovingTube>
                     "-DARGUMENTS=--set|tube.move_time=-1" -DEXPECTED_EXIT_CODE=2
                     "-DEXPECTED_STDERR=error: config key 'tube.move_time' = -1 is outside its allowed range (0, inf)"
                     -P ${expect_run})
    add_test(NAME MovingTube-refuses-a-missing-bed-file
             COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:MovingTube>
                     "-DARGUMENTS=--output|${CMAKE_CURRENT_BINARY_DIR}/MovingTube-missing-bed|--set|tube.bed_file=no-such.restart"
                     -DEXPECTED_EXIT_CODE=2 -P ${expect_run})
endif()
