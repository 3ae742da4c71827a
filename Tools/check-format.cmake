# Fails, listing the files, if any C++ source differs from its clang-format output.
file(GLOB_RECURSE sources ${SOURCE_DIR}/Kernel/*.h ${SOURCE_DIR}/Kernel/*.cpp ${SOURCE_DIR}/Drivers/*.h
     ${SOURCE_DIR}/Drivers/*.cpp ${SOURCE_DIR}/Tests/*.h ${SOURCE_DIR}/Tests/*.cpp ${SOURCE_DIR}/Tools/*.cpp
     ${SOURCE_DIR}/Tools/*.h)
set(unformatted "")
foreach(source ${sources})
    execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror ${source} RESULT_VARIABLE status OUTPUT_QUIET
                    ERROR_QUIET)
    if(NOT status EQUAL 0)
        list(APPEND unformatted ${source})
    endif()
endforeach()
if(unformatted)
    string(REPLACE ";" "\n  " listing "${unformatted}")
    message(FATAL_ERROR "not clang-formatted (run clang-format -i on them):\n  ${listing}")
endif()
list(LENGTH sources count)
message(STATUS "all ${count} C++ sources are clang-formatted")
