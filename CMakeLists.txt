cmake_minimum_required(VERSION 3.20)
project(quadarm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Release: -O3 -DNDEBUG from CMake; -march is left out on purpose so binaries run on any x86-64 CI box.
add_compile_options(-Wall -Wextra)

# AddressSanitizer and UndefinedBehaviorSanitizer for every target of this project (compile and
# link); .ci/run runs the test suite in such a build (build-asan/). The Debian libraries
# (MuJoCo, yaml-cpp, Mesa) are not instrumented: ASan sees their heap use through its malloc, not
# their out-of-bounds accesses. The tests' allocation counter then counts through the sanitizer's
# allocator hooks instead of replacing malloc (tests/support/CMakeLists.txt).
option(QUADARM_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(QUADARM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Debian 12's mujoco config lists /usr/include/libqhull_r among its include dirs: libqhull-dev
# must be installed (the setup script does) or CMake rejects the imported target.
find_package(mujoco REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

enable_testing()
include(GoogleTest)

# Where the models live, so binaries and tests find them from any working directory.
set(QUADARM_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(tests/support)
add_subdirectory(src/qp)
add_subdirectory(src/control)
add_subdirectory(src/model)
add_subdirectory(src/sim)
add_subdirectory(src/plan)
add_subdirectory(src/wbc)
add_subdirectory(src/app)
add_subdirectory(src/render)
add_subdirectory(apps)
add_subdirectory(tests)
