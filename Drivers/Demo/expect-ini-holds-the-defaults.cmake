# Fails unless the driver's .ini file resolves to the same config as the driver's defaults: runs
# COMMAND twice for no time, with and without --config INI, and compares the resolved configs.
foreach(run defaults ini)
    set(directory ${WORK_DIRECTORY}/${run})
    file(REMOVE_RECURSE ${directory})
    set(config_option "")
    if(run STREQUAL "ini")
        set(config_option --config ${INI})
    endif()
    execute_process(COMMAND ${COMMAND} ${config_option} --output ${directory} --set time.max=0
                            --set output.progress=false
                    RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE errors)
    if(NOT status EQUAL 0)
        message(FATAL_ERROR "${run} run: exit code ${status}: ${errors}")
    endif()
    file(GLOB resolved_${run} ${directory}/*.resolved.ini)
    file(READ ${resolved_${run}} text_${run})
endforeach()
if(NOT text_defaults STREQUAL text_ini)
    message(FATAL_ERROR "${INI} differs from the defaults:\n${text_ini}\ndefaults:\n${text_defaults}")
endif()
message(STATUS "${INI} holds the defaults")
