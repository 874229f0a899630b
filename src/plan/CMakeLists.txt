# Planners: references for the whole-body controller.
# quadarm_plan_loco: the trot's gait schedule, LIP MPC, swing trajectories and terrain estimate.
# Pure maths over Eigen and our QP solver (no robot model, no MuJoCo), so they are tested on their own.
add_library(quadarm_plan_loco gait.cpp lip_mpc.cpp swing_trajectory.cpp terrain_estimate.cpp
                             foot_friction_cone.cpp foothold_history.cpp slope_speed_limit.cpp)
target_include_directories(quadarm_plan_loco PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(quadarm_plan_loco PUBLIC quadarm_qp Eigen3::Eigen)

# quadarm_plan: the EE reference governor and the arm IKs (one-shot and per-tick tracking, which
# need the robot model), plus the above.
add_library(quadarm_plan ee_governor.cpp arm_kinematics.cpp arm_ik.cpp arm_tracking_ik.cpp)
target_include_directories(quadarm_plan PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(quadarm_plan PUBLIC quadarm_model quadarm_plan_loco)
