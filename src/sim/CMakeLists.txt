add_library(quadarm_sim simulation.cpp foot_contact_sensor.cpp)
target_include_directories(quadarm_sim PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(quadarm_sim PUBLIC quadarm_model quadarm_control)
