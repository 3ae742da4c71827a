# Benchmarks are not tests: each *Benchmark.cpp here is its own executable, printing
# particle-timesteps per second (or its own figure of merit) and never run by CTest.
file(GLOB benchmark_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Benchmark.cpp)
foreach(source ${benchmark_sources})
    get_filename_component(name ${source} NAME_WE)
    string(REGEX REPLACE "([a-z])([A-Z])" "\\1-\\2" dashed ${name})
    string(TOLOWER ${dashed} target)
    add_executable(${target} ${source})
    target_link_libraries(${target} PRIVATE JanssenKernel janssen_options)
    if(benchmark_FOUND)
        target_link_libraries(${target} PRIVATE benchmark::benchmark)
    endif()
endforeach()
