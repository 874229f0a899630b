# Planners: references for the whole-body controller (EE reference; gait, LIP MPC and IK later).
add_library(quadarm_plan ee_governor.cpp arm_ik.cpp)
target_include_directories(quadarm_plan PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(quadarm_plan PUBLIC quadarm_model)
