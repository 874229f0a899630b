# Offscreen rendering (headless EGL), the video recorder, and the teleoperation input layer.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(ZLIB REQUIRED)

add_library(quadarm_render
  egl_context.cpp
  ffmpeg_encoder.cpp
  follow_camera.cpp
  png_writer.cpp
  scene_renderer.cpp
  tracking_markers.cpp
  video_recorder.cpp)
target_include_directories(quadarm_render PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(quadarm_render PUBLIC quadarm_app mujoco::mujoco
                                     PRIVATE OpenGL::EGL OpenGL::OpenGL ZLIB::ZLIB)

# The keyboard and gamepad input layer: no window, no OpenGL, so it is tested on its own.
add_library(quadarm_teleop ${PROJECT_SOURCE_DIR}/src/app/teleop_input.cpp)
target_include_directories(quadarm_teleop PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(quadarm_teleop PUBLIC quadarm_control Eigen3::Eigen)

# Tests (issue 5). The gtests of tests/render/ (the input layer's need no window and no OpenGL;
# the rendering ones use headless EGL), and the end-to-end checks of tests/tools/: the video of
# `quadarm run --video` (ffprobe), the plot tool on a logged run, the viewer under Xvfb.
set(QUADARM_RENDER_TESTS ${PROJECT_SOURCE_DIR}/tests/render)
add_executable(render_tests
  ${QUADARM_RENDER_TESTS}/follow_camera_test.cpp
  ${QUADARM_RENDER_TESTS}/png_writer_test.cpp
  ${QUADARM_RENDER_TESTS}/scene_renderer_test.cpp
  ${QUADARM_RENDER_TESTS}/tracking_markers_test.cpp
  ${QUADARM_RENDER_TESTS}/video_recorder_test.cpp)
target_link_libraries(render_tests PRIVATE quadarm_render ZLIB::ZLIB GTest::gtest_main)
target_compile_definitions(render_tests PRIVATE QUADARM_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
                                                QUADARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60)

add_executable(teleop_tests ${QUADARM_RENDER_TESTS}/teleop_input_test.cpp)
target_link_libraries(teleop_tests PRIVATE quadarm_teleop GTest::gtest_main)
gtest_discover_tests(teleop_tests DISCOVERY_TIMEOUT 60)

# The scripts run with Debian's python3 (matplotlib, numpy), not whatever python is first on PATH,
# and leave no __pycache__ in the source tree.
set(QUADARM_TOOL_TEST_ENV
  PYTHONDONTWRITEBYTECODE=1
  QUADARM_CLI=$<TARGET_FILE:quadarm>
  QUADARM_VIEWER=$<TARGET_FILE:quadarm-viewer>
  QUADARM_SOURCE_DIR=${PROJECT_SOURCE_DIR})
foreach(script video_test plot_run_test viewer_test seed_sweep_test)
  add_test(NAME tools.${script}
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/tools/${script}.py -v)
  set_tests_properties(tools.${script} PROPERTIES ENVIRONMENT "${QUADARM_TOOL_TEST_ENV}"
                                                  TIMEOUT 300)
endforeach()
