add_executable(PouredColumn Demo/PouredColumn.cpp)
target_link_libraries(PouredColumn PRIVATE JanssenKernel janssen_options)
add_subdirectory(Janssen)
add_subdirectory(Tutorials)

# The demo driver runs as a program: --help lists its keys, bad config values end it with one line
# and exit code 2, and its .ini file holds exactly its defaults.
if(JANSSEN_BUILD_TESTS)
    enable_testing() # the top level enables it only after adding this directory
    set(expect_run ${CMAKE_CURRENT_SOURCE_DIR}/Demo/expect-run.cmake)
    add_test(NAME PouredColumn-help
             COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:PouredColumn> -DARGUMENTS=--help
                     -DEXPECTED_EXIT_CODE=0 "-DEXPECTED_STDOUT=species.restitution = 0.8  (double, (0, 1])"
                     -P ${expect_run})
    add_test(NAME PouredColumn-refuses-a-value-outside-its-range
             COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:PouredColumn>
                     "-DARGUMENTS=--set|species.restitution=1.5" -DEXPECTED_EXIT_CODE=2
                     "-DEXPECTED_STDERR=error: config key 'species.restitution' = 1.5 is outside its allowed range (0, 1]"
                     -P ${expect_run})
    add_test(NAME PouredColumn-ini-holds-the-defaults
             COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:PouredColumn>
                     -DINI=${CMAKE_CURRENT_SOURCE_DIR}/Demo/PouredColumn.ini
                     -DWORK_DIRECTORY=${CMAKE_CURRENT_BINARY_DIR}/PouredColumn-ini-test
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/Demo/expect-ini-holds-the-defaults.cmake)
endif()
