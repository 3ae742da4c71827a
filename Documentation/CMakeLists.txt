# API documentation (Doxygen) and the tests that keep the documents honest.
#
#   cmake --build <build> --target doc     HTML of the Kernel and Drivers headers in <build>/doc/html
#
# Tests (need Tools/install-dependencies.sh's doxygen and /usr/bin/python3):
#   doxygen-kernel-documented   doxygen on Kernel/ with warnings as errors: every public class,
#                               function and member of the Kernel documented, no doc-comment errors
#   readme-commands             every path, executable and option in README.md's commands exists
find_package(Doxygen QUIET)
set(doxyfile_template ${CMAKE_CURRENT_SOURCE_DIR}/Doxygen/Doxyfile.in)

# The HTML documentation: Kernel and Drivers. Warnings are shown, not fatal (the test is).
set(DOXYGEN_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/doc)
set(DOXYGEN_INPUT "${PROJECT_SOURCE_DIR}/Kernel ${PROJECT_SOURCE_DIR}/Drivers")
set(DOXYGEN_WARN_AS_ERROR NO)
set(DOXYGEN_GENERATE_HTML YES)
configure_file(${doxyfile_template} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)

# The check: Kernel only, every warning an error, into a folder the test empties first.
set(DOXYGEN_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/doxygen-check)
set(DOXYGEN_INPUT "${PROJECT_SOURCE_DIR}/Kernel")
set(DOXYGEN_WARN_AS_ERROR FAIL_ON_WARNINGS)
configure_file(${doxyfile_template} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile.check @ONLY)

if(DOXYGEN_FOUND)
    add_custom_target(doc
        COMMAND ${DOXYGEN_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
        COMMAND ${CMAKE_COMMAND} -E echo "API documentation: ${PROJECT_BINARY_DIR}/doc/html/index.html"
        WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
        COMMENT "Doxygen: HTML documentation of Kernel/ and Drivers/"
        VERBATIM)
else()
    add_custom_target(doc
        COMMAND ${CMAKE_COMMAND} -E echo "doxygen is not installed: run bash Tools/install-dependencies.sh"
        COMMAND ${CMAKE_COMMAND} -E false
        VERBATIM)
endif()

if(JANSSEN_BUILD_TESTS)
    enable_testing()
    # Without doxygen the test fails and says why, rather than silently not existing.
    add_test(NAME doxygen-kernel-documented
             COMMAND ${CMAKE_COMMAND} "-DDOXYGEN=${DOXYGEN_EXECUTABLE}"
                     -DDOXYFILE=${CMAKE_CURRENT_BINARY_DIR}/Doxyfile.check
                     -DOUTPUT_DIRECTORY=${CMAKE_CURRENT_BINARY_DIR}/doxygen-check
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/Doxygen/check-documented.cmake
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(doxygen-kernel-documented PROPERTIES TIMEOUT 120)

    add_test(NAME readme-commands
             COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/Tools/check-readme-commands.py
                     --source ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/README.md
                     ${PROJECT_SOURCE_DIR}/Documentation/UserGuide.md ${PROJECT_SOURCE_DIR}/Documentation/Performance.md)
    set_tests_properties(readme-commands PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1" TIMEOUT 120)
endif()
