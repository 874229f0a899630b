add_executable(quadarm quadarm.cpp)
target_link_libraries(quadarm PRIVATE quadarm_app quadarm_render CLI11::CLI11)
set_target_properties(quadarm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The interactive viewer: the only GUI code (a GLFW window; teleoperation by keyboard and gamepad).
find_package(glfw3 3.3 REQUIRED)
add_executable(quadarm-viewer quadarm_viewer.cpp)
target_link_libraries(quadarm-viewer PRIVATE quadarm_app quadarm_render quadarm_teleop glfw
                                             CLI11::CLI11)
set_target_properties(quadarm-viewer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
