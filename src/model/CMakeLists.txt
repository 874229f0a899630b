add_library(quadarm_model
  mujoco_handles.cpp
  robot_model.cpp
  robot_dynamics.cpp)
target_include_directories(quadarm_model PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(quadarm_model PUBLIC Eigen3::Eigen mujoco::mujoco)
