# The Janssen experiments: one shared base class and three small drivers.
add_library(JanssenBed STATIC JanssenBed.cpp)
target_include_directories(JanssenBed PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(JanssenBed PUBLIC JanssenKernel PRIVATE janssen_options)
foreach(driver StaticBed MovingWall FreeWall)
    add_executable(${driver} ${driver}.cpp)
    target_link_libraries(${driver} PRIVATE JanssenBed janssen_options)
endforeach()
