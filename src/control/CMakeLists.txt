# The controller interface (RobotState, OperatorCommand, JointCommand, Controller): Eigen only.
add_library(quadarm_control operator_command.cpp)
target_include_directories(quadarm_control PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(quadarm_control PUBLIC Eigen3::Eigen)
