add_executable(quadarm quadarm.cpp)
target_link_libraries(quadarm PRIVATE quadarm_app quadarm_render CLI11::CLI11)
set_target_properties(quadarm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The interactive viewer: the only GUI code (a GLFW window; teleoperation by keyboard and gamepad).
find_package(glfw3 3.3 REQUIRED)
add_executable(quadarm-viewer quadarm_viewer.cpp)
target_link_libraries(quadarm-viewer PRIVATE quadarm_app quadarm_render quadarm_teleop glfw
                                             CLI11::CLI11)
set_target_properties(quadarm-viewer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The controller's random-tick fuzz (issue 8): counts non-finite or over-limit commands,
# exceptions and allocations over random states and operator input.
add_executable(controller_fuzz controller_fuzz.cpp)
target_link_libraries(controller_fuzz PRIVATE quadarm_app quadarm_test_support CLI11::CLI11)
set_target_properties(controller_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
