# The Kernel library: everything a simulation needs, and nothing specific to any experiment.
file(GLOB_RECURSE kernel_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(JanssenKernel STATIC ${kernel_sources})
target_include_directories(JanssenKernel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(JanssenKernel
    PUBLIC Eigen3::Eigen Boost::program_options ${VTK_LIBRARIES}
    PRIVATE janssen_options OpenMP::OpenMP_CXX)
vtk_module_autoinit(TARGETS JanssenKernel MODULES ${VTK_LIBRARIES})
