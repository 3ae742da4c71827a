# Runs doxygen with WARN_AS_ERROR = FAIL_ON_WARNINGS (Doxyfile.check) into an emptied folder and
# fails, listing the warnings, if any public Kernel class or member is undocumented or a doc comment
# is malformed. Arguments: -DDOXYGEN=<doxygen> -DDOXYFILE=<Doxyfile.check> -DOUTPUT_DIRECTORY=<dir>.
if(NOT DOXYGEN)
    message(FATAL_ERROR "doxygen is not installed: run bash Tools/install-dependencies.sh and reconfigure")
endif()
file(REMOVE_RECURSE ${OUTPUT_DIRECTORY})
file(MAKE_DIRECTORY ${OUTPUT_DIRECTORY})
execute_process(COMMAND ${DOXYGEN} ${DOXYFILE} RESULT_VARIABLE status OUTPUT_VARIABLE output
                ERROR_VARIABLE warnings)
if(NOT status EQUAL 0 OR NOT warnings STREQUAL "")
    message(FATAL_ERROR "doxygen found undocumented or badly documented Kernel code (exit ${status}):\n"
                        "${warnings}")
endif()
message(STATUS "doxygen: every public Kernel class and member is documented")
