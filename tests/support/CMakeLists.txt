# Test-only helpers shared by every test binary. The allocation counter replaces malloc in a
# normal build; under the sanitizers (which own malloc) it counts through their allocator hooks.
if(QUADARM_SANITIZE)
  set(QUADARM_ALLOC_COUNTER alloc_counter_sanitizer.cpp)
else()
  set(QUADARM_ALLOC_COUNTER alloc_counter.cpp)
endif()
add_library(quadarm_test_support STATIC ${QUADARM_ALLOC_COUNTER} process.cpp)
target_include_directories(quadarm_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
