add_library(quadarm_model
  input_file.cpp
  mujoco_handles.cpp
  robot_model.cpp
  robot_dynamics.cpp)
target_include_directories(quadarm_model PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(quadarm_model PUBLIC Eigen3::Eigen mujoco::mujoco)
