# Test-only helpers shared by every test binary.
add_library(quadarm_test_support STATIC alloc_counter.cpp process.cpp)
target_include_directories(quadarm_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
