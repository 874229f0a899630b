find_package(nlohmann_json REQUIRED)
add_library(quadarm_app
  controller_factory.cpp
  csv_log.cpp
  hqp_dump.cpp
  limit_metrics.cpp
  loco_metrics.cpp
  metrics.cpp
  output_file.cpp
  random_teleop.cpp
  run.cpp
  scenario.cpp
  scenario_setup.cpp
  sim_hand.cpp
  timeline.cpp
  tracking_metrics.cpp
  yaml_reader.cpp)
target_include_directories(quadarm_app PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(quadarm_app PUBLIC quadarm_sim quadarm_wbc yaml-cpp nlohmann_json::nlohmann_json)
target_compile_definitions(quadarm_app PRIVATE QUADARM_DEFAULT_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
