# Command-line tools for restart files: restart-info prints what one holds, restart-to-vtk writes
# its state as VTK files for ParaView.
add_executable(restart-info RestartInfo.cpp)
target_link_libraries(restart-info PRIVATE JanssenKernel janssen_options)
add_executable(restart-to-vtk RestartToVtk.cpp)
target_link_libraries(restart-to-vtk PRIVATE JanssenKernel janssen_options)

# Bad input ends a tool with one line on stderr that names the file, and exit code 2.
if(JANSSEN_BUILD_TESTS)
    enable_testing() # this directory is added before the top level enables testing
    set(not_a_restart_file ${PROJECT_SOURCE_DIR}/LICENSE)
    set(missing_file ${CMAKE_CURRENT_BINARY_DIR}/no-such.restart)
    foreach(tool restart-info restart-to-vtk)
        add_test(NAME ${tool}-refuses-a-missing-file
                 COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:${tool}> -DARGUMENT=${missing_file}
                         -DEXPECTED_EXIT_CODE=2 "-DEXPECTED_MESSAGE=does not exist"
                         -P ${CMAKE_CURRENT_SOURCE_DIR}/expect-one-line-error.cmake)
        add_test(NAME ${tool}-refuses-a-file-that-is-not-a-restart-file
                 COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:${tool}> -DARGUMENT=${not_a_restart_file}
                         -DEXPECTED_EXIT_CODE=2 "-DEXPECTED_MESSAGE=not a restart file"
                         -P ${CMAKE_CURRENT_SOURCE_DIR}/expect-one-line-error.cmake)
    endforeach()

    # On a real restart file, written by a short run of the demo driver, both tools succeed.
    if(TARGET PouredColumn)
        set(example_directory ${CMAKE_CURRENT_BINARY_DIR}/restart-tools-example)
        set(example_file ${example_directory}/PouredColumn.restart)
        add_test(NAME restart-tools-write-an-example-restart-file
                 COMMAND PouredColumn --output ${example_directory} --set time.max=0.002
                         --set particles.count=50 --set output.progress=false)
        set_tests_properties(restart-tools-write-an-example-restart-file PROPERTIES FIXTURES_SETUP restart-example)
        add_test(NAME restart-info-describes-a-restart-file COMMAND restart-info ${example_file})
        set_tests_properties(restart-info-describes-a-restart-file PROPERTIES FIXTURES_REQUIRED restart-example
                             PASS_REGULAR_EXPRESSION "format version +2.*particles +50\n.*particle ids +0 to 49\n.*wall springs")
        add_test(NAME restart-to-vtk-converts-a-restart-file
                 COMMAND restart-to-vtk ${example_file} ${example_directory}/vtk)
        set_tests_properties(restart-to-vtk-converts-a-restart-file PROPERTIES FIXTURES_REQUIRED restart-example)
    endif()
endif()
