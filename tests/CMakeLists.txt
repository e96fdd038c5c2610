# Unit tests (GoogleTest, registered with CTest) and benchmarks (Google Benchmark).
set(RGBT_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Real data for tests")

add_executable(rgbt_unit_tests
  unit/box_file_test.cpp
  unit/metrics_test.cpp
  unit/reference_scores_test.cpp
  unit/reset_metrics_test.cpp
  unit/sgt_test.cpp
  unit/tracking_test.cpp
  unit/test_data.cpp
)
target_include_directories(rgbt_unit_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_unit_tests PRIVATE rgbt_app GTest::gtest_main opencv_imgcodecs)
target_compile_definitions(rgbt_unit_tests PRIVATE RGBT_SHARED_DATA="${RGBT_SHARED_DATA}")
rgbt_target_defaults(rgbt_unit_tests)
include(GoogleTest)
gtest_discover_tests(rgbt_unit_tests DISCOVERY_TIMEOUT 60)

# Its own process: it replaces the global allocator to count every allocation.
add_executable(rgbt_sgt_allocation_test unit/sgt_allocation_test.cpp unit/test_data.cpp)
target_include_directories(rgbt_sgt_allocation_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_sgt_allocation_test PRIVATE rgbt_app GTest::gtest_main)
target_compile_definitions(rgbt_sgt_allocation_test PRIVATE RGBT_SHARED_DATA="${RGBT_SHARED_DATA}")
rgbt_target_defaults(rgbt_sgt_allocation_test)
gtest_discover_tests(rgbt_sgt_allocation_test DISCOVERY_TIMEOUT 60)

add_executable(rgbt_benchmarks bench/eval_bench.cpp bench/tracker_bench.cpp)
target_include_directories(rgbt_benchmarks PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_benchmarks PRIVATE rgbt_app benchmark::benchmark_main)
target_compile_definitions(rgbt_benchmarks PRIVATE RGBT_SHARED_DATA="${RGBT_SHARED_DATA}")
rgbt_target_defaults(rgbt_benchmarks)

foreach(cli_case eval-rgbt234 eval-named-trackers-ranked eval-bad-row eval-missing-dataset
                 track-sequence track-unknown-tracker track-dataset-shards-and-resume
                 track-reset-protocol)
  add_test(NAME cli.${cli_case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_tests.sh ${cli_case}
                   $<TARGET_FILE:rgbt-rig> ${RGBT_SHARED_DATA})
  set_tests_properties(cli.${cli_case} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()

# One formatter configuration for the tree: a file that drifts from it fails the build's tests.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  file(GLOB_RECURSE formatted_sources CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/app/*.cpp ${PROJECT_SOURCE_DIR}/app/*.h
       ${PROJECT_SOURCE_DIR}/tracker/*.cpp ${PROJECT_SOURCE_DIR}/tracker/*.h
       ${PROJECT_SOURCE_DIR}/tests/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.h)
  add_test(NAME format COMMAND ${CLANG_FORMAT} --dry-run -Werror ${formatted_sources})
endif()
