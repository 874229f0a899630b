# One test binary per module; each file in tests/<module>/ mirrors a header in include/quadarm/.
function(quadarm_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} quadarm_test_support GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE QUADARM_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
                                             QUADARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             QUADARM_CLI="$<TARGET_FILE:quadarm>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

quadarm_test(model_tests SOURCES model/input_file_test.cpp model/robot_dynamics_test.cpp
                          ${CMAKE_CURRENT_SOURCE_DIR}/support/alloc_counter_test.cpp
                          model/robot_model_test.cpp LIBS quadarm_model)
quadarm_test(sim_tests SOURCES sim/simulation_test.cpp LIBS quadarm_sim quadarm_wbc)
quadarm_test(app_tests SOURCES app/scenario_test.cpp app/cli_test.cpp app/cli_input_test.cpp
                        app/timeline_test.cpp app/loco_metrics_test.cpp app/random_teleop_test.cpp
                        app/limit_metrics_test.cpp app/csv_log_test.cpp LIBS quadarm_app)
target_compile_definitions(app_tests PRIVATE QUADARM_HQP_SOLVE="$<TARGET_FILE:hqp_solve>")
quadarm_test(wbc_tests SOURCES wbc/stand_controller_test.cpp wbc/tasks_test.cpp
                        wbc/manipulation_controller_test.cpp wbc/trot_controller_test.cpp
                        wbc/mode_supervisor_test.cpp wbc/arm_holding_torque_test.cpp
                        wbc/payload_observer_test.cpp wbc/loco_tasks_test.cpp
             LIBS quadarm_wbc quadarm_sim)
add_dependencies(app_tests quadarm hqp_solve)

# Issue 12: the seeded fuzz of the tools' inputs (tests/app/fuzz_test.cpp), a binary of its own
# (CTest names FuzzTest.*; about a minute on one core).
quadarm_test(fuzz_tests SOURCES app/fuzz_test.cpp)
target_compile_definitions(fuzz_tests PRIVATE QUADARM_HQP_SOLVE="$<TARGET_FILE:hqp_solve>")
add_dependencies(fuzz_tests quadarm hqp_solve)

# The paper's experiments as closed-loop checks: each scenario's own `expect` block decides.
foreach(scenario stand manip_teleop manip_reach_ground manip_reach_far manip_fast manip_payload
                 manip_push trot_flat trot_push chicken_head mode_switch
                 trot_ee_moving slope20 slope20_slow stairs10_up_down)
  add_test(NAME scenario_${scenario}
           COMMAND quadarm run ${PROJECT_SOURCE_DIR}/scenarios/${scenario}.yaml --headless)
endforeach()
# The soaks in short (issue 8): 20 s of each, two seeds of the nervous operator.
foreach(seed 1 2)
  add_test(NAME scenario_manip_soak_20s_seed${seed}
           COMMAND quadarm run ${PROJECT_SOURCE_DIR}/scenarios/manip_soak.yaml --headless
                   --duration 20 --seed ${seed})
endforeach()
foreach(seed 1 2)
  add_test(NAME scenario_trot_soak_20s_seed${seed}
           COMMAND quadarm run ${PROJECT_SOURCE_DIR}/scenarios/trot_soak.yaml --headless
                   --duration 20 --seed ${seed})
  add_test(NAME scenario_locomanip_soak_20s_seed${seed}
           COMMAND quadarm run ${PROJECT_SOURCE_DIR}/scenarios/locomanip_soak.yaml --headless
                   --duration 20 --seed ${seed})
endforeach()
# The slope's random operators (sweeps/, issue 11), without and with pushes, in short: their
# first 10 s, up the ramp.
foreach(seed 1 2)
  add_test(NAME sweep_slope20_random_10s_seed${seed}
           COMMAND quadarm run ${PROJECT_SOURCE_DIR}/sweeps/slope20_random.yaml --headless
                   --duration 10 --seed ${seed})
  add_test(NAME sweep_slope20_random_push_10s_seed${seed}
           COMMAND quadarm run ${PROJECT_SOURCE_DIR}/sweeps/slope20_random_push.yaml --headless
                   --duration 10 --seed ${seed})
  # The stairs' random operator with pushes: its first 15 s, up the steps.
  add_test(NAME sweep_stairs10_random_push_15s_seed${seed}
           COMMAND quadarm run ${PROJECT_SOURCE_DIR}/sweeps/stairs10_random_push.yaml --headless
                   --duration 15 --seed ${seed})
endforeach()
add_test(NAME scenario_manip_abuse_20s
         COMMAND quadarm run ${PROJECT_SOURCE_DIR}/scenarios/manip_abuse.yaml --headless --duration 20)

add_executable(wbc_bench ${PROJECT_SOURCE_DIR}/bench/wbc_bench.cpp)
target_link_libraries(wbc_bench PRIVATE quadarm_wbc quadarm_sim benchmark::benchmark)
target_compile_definitions(wbc_bench PRIVATE QUADARM_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
set_target_properties(wbc_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_executable(arm_ik_bench ${PROJECT_SOURCE_DIR}/bench/arm_ik_bench.cpp)
target_link_libraries(arm_ik_bench PRIVATE quadarm_plan benchmark::benchmark)
target_compile_definitions(arm_ik_bench PRIVATE QUADARM_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
set_target_properties(arm_ik_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

# plan/: the trot's gait, LIP MPC and swing trajectories (pure maths: no model, no MuJoCo), the EE
# governor and the arm IKs (on the robot model).
quadarm_test(plan_tests SOURCES plan/gait_test.cpp plan/lip_mpc_test.cpp plan/swing_trajectory_test.cpp
                         plan/terrain_estimate_test.cpp plan/foot_friction_cone_test.cpp
                         plan/foothold_history_test.cpp plan/slope_speed_limit_test.cpp
                         plan/ee_governor_test.cpp plan/arm_tracking_ik_test.cpp
                         LIBS quadarm_plan)
# The controller fuzz in short (issue 8 item 9): 1e4 random ticks, every count 0.
add_test(NAME controller_fuzz_1e4 COMMAND controller_fuzz --ticks 10000 --seed 1)
