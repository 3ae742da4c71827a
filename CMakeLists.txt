cmake_minimum_required(VERSION 3.25)
project(JanssenDPM VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Discrete element method framework for the dynamic Janssen effect")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(JANSSEN_NATIVE "Optimise for the build machine's CPU (-march=native)" OFF)
option(JANSSEN_BUILD_TESTS "Build the GoogleTest unit and regression tests" ON)
option(JANSSEN_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(JANSSEN_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

# Warnings and optimisation flags are carried by this interface target so that every
# JanssenDPM target gets them, but third-party headers (included as SYSTEM) do not.
add_library(janssen_options INTERFACE)
target_compile_options(janssen_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)
# sqrt never sets errno here, so the compiler may use the square-root instruction without a check
# and a library call for negative arguments, and vectorise it. It changes no result: IEEE sqrt is
# correctly rounded either way.
# No fused multiply-adds: every build (baseline, -march=native, the vector kernels' AVX clones)
# then rounds the same way, so their trajectories agree bit for bit.
target_compile_options(janssen_options INTERFACE -fno-math-errno -ffp-contract=off)
if(JANSSEN_WARNINGS_AS_ERRORS)
    target_compile_options(janssen_options INTERFACE -Werror)
endif()
if(JANSSEN_NATIVE)
    target_compile_options(janssen_options INTERFACE -march=native)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOCore IOXML)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

if(JANSSEN_BUILD_TESTS)
    enable_testing() # before the subdirectories, so that Drivers/ and Tools/ can add their tests
endif()

add_subdirectory(Kernel)
add_subdirectory(Drivers)
add_subdirectory(Tools)
add_subdirectory(Documentation) # Doxygen target `doc` and the documentation tests

if(JANSSEN_BUILD_TESTS)
    find_package(GTest REQUIRED)
    add_subdirectory(Tests/Unit)
    add_subdirectory(Tests/Regression)
    add_subdirectory(Tests/Analysis)
endif()

if(JANSSEN_BUILD_BENCHMARKS)
    find_package(benchmark QUIET)
    add_subdirectory(Tests/Benchmarks)
endif()
