# Every *Test.cpp in this folder is one GoogleTest file of the unit-test executable; CTest sees each
# test case separately.
file(GLOB unit_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
add_executable(unit-tests ${unit_test_sources})
target_link_libraries(unit-tests PRIVATE JanssenKernel janssen_options GTest::gtest GTest::gtest_main)
include(GoogleTest)
# OMP_WAIT_POLICY=passive: the two-thread tests must not spin-wait when CTest runs other tests
# beside them on a 2-core machine (they timed out at 300 s that way; passive, they take 8 s).
gtest_discover_tests(unit-tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ENVIRONMENT "OMP_WAIT_POLICY=passive")
