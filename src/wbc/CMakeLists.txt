add_library(quadarm_wbc stand_controller.cpp tasks.cpp loco_tasks.cpp whole_body_core.cpp payload_observer.cpp arm_holding_torque.cpp arm_target.cpp mode_supervisor.cpp
                        manipulation_stack.cpp trot_stack.cpp)
target_include_directories(quadarm_wbc PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(quadarm_wbc PUBLIC quadarm_model quadarm_control quadarm_plan
                                         quadarm_plan_loco quadarm_qp)
