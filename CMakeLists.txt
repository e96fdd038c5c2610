# Top-level build of rgbt-rig: the RGB-thermal tracking rig's firmware, tracker and evaluation toolkit.
cmake_minimum_required(VERSION 3.25)
project(rgbt-rig VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RGBT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" ON)
option(RGBT_BUILD_TESTS "Build the unit tests and benchmarks" ON)
# ON (scripts/fuzz.sh, with clang) links the fuzz targets with libFuzzer instead of a replay main.
option(RGBT_FUZZ "Link tests/fuzz's targets with libFuzzer (clang)" OFF)
option(RGBT_COUNT_ALLOCATIONS "Build the test that replaces the allocator to count allocations" ON)
# OFF builds what has no device or application dependencies (rt, calibration, SGT) and their tests:
# what CI cross-builds for the boards and runs under qemu-user.
option(RGBT_BUILD_RIG "Build base, the drivers, the tracker, the benchmark and rgbt-rig (V4L2, libgpiod, yaml-cpp, CLI11, nlohmann-json)" ON)

include(cmake/rgbt_target.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
if(RGBT_BUILD_RIG)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio tracking)
  find_package(yaml-cpp REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod)
  # The console's HTTP server and the `ctl` client (docs/console.md: why cpp-httplib).
  pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
else()
  include(cmake/opencv_modules.cmake)
  rgbt_find_opencv_modules(core imgproc)
endif()

add_subdirectory(rt)
add_subdirectory(calibration)
if(NOT RGBT_BUILD_RIG)
  add_subdirectory(tracker/sgt)
  add_subdirectory(drivers)  # rgbt_control alone: the turntable's logic
endif()
if(RGBT_BUILD_RIG)
  # base is below every folder; the board core (rt, calibration, SGT) does not use it yet.
  add_subdirectory(base)
  add_subdirectory(drivers)
  add_subdirectory(tracker)
  add_subdirectory(eval)
  add_subdirectory(rig)
  add_subdirectory(operator)
  add_subdirectory(app)
  include(cmake/packaging.cmake)
endif()

if(RGBT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  if(RGBT_BUILD_RIG)
    find_package(benchmark REQUIRED)
  endif()
  add_subdirectory(tests)
endif()
