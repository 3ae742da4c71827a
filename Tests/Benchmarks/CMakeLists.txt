# Benchmarks: not tests. Each prints particle-timesteps per second.
add_executable(settled-bed-benchmark SettledBedBenchmark.cpp)
target_link_libraries(settled-bed-benchmark PRIVATE JanssenKernel janssen_options)
