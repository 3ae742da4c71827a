# Every *Test.cpp in this folder is one GoogleTest file of the unit-test executable; CTest sees each
# test case separately.
file(GLOB unit_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
add_executable(unit-tests ${unit_test_sources})
target_link_libraries(unit-tests PRIVATE JanssenKernel janssen_options GTest::gtest GTest::gtest_main)
include(GoogleTest)
# The multi-threaded tests share 2 cores with the other tests CTest runs beside them: the force
# loops' threads spin only 50 us, then yield the core at each check and sleep after 2 ms
# (Kernel/Parallel/PassSignal.h), so they do not hold a core another test needs.
gtest_discover_tests(unit-tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
