add_executable(quadarm quadarm.cpp)
target_link_libraries(quadarm PRIVATE quadarm_app CLI11::CLI11)
set_target_properties(quadarm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
