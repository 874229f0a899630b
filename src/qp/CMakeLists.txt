# qp/: dense QP and hierarchical QP solvers. Depends on Eigen alone.
set(QUADARM_QP_SOURCES
    ${PROJECT_SOURCE_DIR}/src/qp/qp_status.cpp
    ${PROJECT_SOURCE_DIR}/src/qp/dual_active_set.cpp
    ${PROJECT_SOURCE_DIR}/src/qp/dense_qp.cpp
    ${PROJECT_SOURCE_DIR}/src/qp/task.cpp
    ${PROJECT_SOURCE_DIR}/src/qp/null_space_cascade.cpp
    ${PROJECT_SOURCE_DIR}/src/qp/hqp.cpp
    ${PROJECT_SOURCE_DIR}/src/qp/hqp_problem_file.cpp)

add_library(quadarm_qp STATIC ${QUADARM_QP_SOURCES})
target_include_directories(quadarm_qp PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(quadarm_qp PUBLIC Eigen3::Eigen)

add_executable(hqp_solve ${PROJECT_SOURCE_DIR}/apps/hqp_solve.cpp)
target_link_libraries(hqp_solve PRIVATE quadarm_qp)
set_target_properties(hqp_solve PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The tests link a second build of the same sources with Eigen's run-time allocation check
# compiled in (EIGEN_RUNTIME_NO_MALLOC) and Eigen's assertions reporting to the tests: Eigen
# allocates with malloc, which the operator-new counter of quadarm_test_support cannot see.
add_library(quadarm_qp_checked STATIC ${QUADARM_QP_SOURCES})
target_include_directories(quadarm_qp_checked PUBLIC ${PROJECT_SOURCE_DIR}/include
                                                     ${PROJECT_SOURCE_DIR}/tests/qp)
target_link_libraries(quadarm_qp_checked PUBLIC Eigen3::Eigen)
target_compile_definitions(quadarm_qp_checked PUBLIC EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(quadarm_qp_checked
                       PUBLIC "SHELL:-include ${PROJECT_SOURCE_DIR}/tests/qp/eigen_checks.h")

file(GLOB QUADARM_QP_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/qp/*.cpp)
add_executable(qp_tests ${QUADARM_QP_TEST_SOURCES})
target_link_libraries(qp_tests PRIVATE quadarm_qp_checked quadarm_test_support GTest::gtest_main)
target_compile_definitions(qp_tests PRIVATE QUADARM_HQP_SOLVE="$<TARGET_FILE:hqp_solve>"
                                           QUADARM_QP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/qp/data")
add_dependencies(qp_tests hqp_solve)
gtest_discover_tests(qp_tests DISCOVERY_TIMEOUT 60)

add_executable(hqp_bench ${PROJECT_SOURCE_DIR}/bench/hqp_bench.cpp
                         ${PROJECT_SOURCE_DIR}/tests/qp/random_problems.cpp)
target_include_directories(hqp_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/qp)
target_link_libraries(hqp_bench PRIVATE quadarm_qp benchmark::benchmark)
target_compile_definitions(hqp_bench PRIVATE QUADARM_QP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/qp/data")
set_target_properties(hqp_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
