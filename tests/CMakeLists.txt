# Unit tests (GoogleTest, registered with CTest) and benchmarks (Google Benchmark).
set(RGBT_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Real data for tests")

include(GoogleTest)

# A test or benchmark program that reads the shared data, linked with `libraries`;
# `main_library` brings its main().
function(rgbt_test_program name main_library libraries)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${libraries} ${main_library})
  target_compile_definitions(${name} PRIVATE RGBT_SHARED_DATA="${RGBT_SHARED_DATA}"
                                             RGBT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  rgbt_target_defaults(${name})
endfunction()

# The libraries without devices (rt, calibration, SGT): built for every target, the boards
# included. Reading real images needs OpenCV's codecs, which a board's core build may lack.
set(core_test_sources unit/calibration/alignment_estimator_test.cpp unit/calibration/calibration_test.cpp unit/rt/rt_test.cpp
                      unit/calibration/thermal_registration_test.cpp
                      unit/tracker/rendered_scene.cpp unit/tracker/scale_filter_test.cpp unit/tracker/sgt_core_test.cpp
                      unit/tracker/sgt_exactness_test.cpp unit/tracker/sgt_weights_test.cpp
                      unit/tracker/track_state_test.cpp
                      unit/drivers/servo_test.cpp unit/drivers/turntable_test.cpp unit/test_data.cpp)
set(core_test_libraries rgbt_rt rgbt_calibration rgbt_sgt rgbt_control opencv_imgproc)
if(TARGET opencv_imgcodecs)
  list(APPEND core_test_sources unit/calibration/alignment_roadscene_test.cpp)
  list(APPEND core_test_libraries opencv_imgcodecs)
endif()
# Its plain forms must round as the tracker does, unfused, on the boards too (tracker/sgt).
set_source_files_properties(unit/tracker/sgt_exactness_test.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
rgbt_test_program(rgbt_core_tests GTest::gtest_main "${core_test_libraries}" ${core_test_sources})
gtest_discover_tests(rgbt_core_tests DISCOVERY_TIMEOUT 120)

# SGT's per-frame workload, whose instructions scripts/instructions-per-frame.sh counts on each ISA.
add_executable(rgbt_sgt_frames bench/sgt_frames.cpp unit/tracker/rendered_scene.cpp)
target_include_directories(rgbt_sgt_frames PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_sgt_frames PRIVATE rgbt_sgt)
rgbt_target_defaults(rgbt_sgt_frames)

if(NOT RGBT_BUILD_RIG)
  return()
endif()

rgbt_test_program(rgbt_unit_tests GTest::gtest_main "rgbt_app;PkgConfig::HTTPLIB"
  unit/base/base_test.cpp
  unit/operator/console_test.cpp
  unit/operator/front_door_test.cpp
  unit/eval/box_file_test.cpp
  unit/app/camera_profiles_test.cpp
  unit/rig/closed_loop_test.cpp
  unit/drivers/frame_conversion_test.cpp
  unit/drivers/gpio_test.cpp
  unit/app/input_validation_test.cpp
  unit/drivers/file_camera_test.cpp
  unit/drivers/raw_container_test.cpp
  unit/eval/long_term_cut_test.cpp
  unit/eval/long_term_test.cpp
  unit/eval/metrics_test.cpp
  unit/eval/reference_scores_test.cpp
  unit/eval/reset_metrics_test.cpp
  unit/rig/frame_pairing_test.cpp
  unit/rig/rig_loop_test.cpp
  unit/rig/session_folder_test.cpp
  unit/rig/target_wait_test.cpp
  unit/tracker/sgt_test.cpp
  unit/drivers/sim_camera_test.cpp
  unit/rig/thermal_reuse_test.cpp
  unit/app/tracking_test.cpp
  unit/drivers/v4l2_camera_test.cpp
  unit/test_data.cpp
)
# ctest runs the tests on the real clock alone (RUN_SERIAL), the rest two at a time: a loaded
# machine makes a real-time test late, never a virtual-time one wrong.
set(real_time_unit_tests
    "Console.*:V4l2Camera.*:Turntable.RunsOnItsOwnThreadInRealTime:FileCamera.WaitsOnTheRealClockToo")
gtest_discover_tests(rgbt_unit_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${real_time_unit_tests}")
gtest_discover_tests(rgbt_unit_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${real_time_unit_tests}"
                     PROPERTIES RUN_SERIAL TRUE)

# The annotation model and its workbench: a small program, so a change there builds two test files.
rgbt_test_program(rgbt_annotation_tests GTest::gtest_main "rgbt_app;PkgConfig::HTTPLIB"
                  unit/operator/annotation_test.cpp unit/operator/workbench_test.cpp unit/test_data.cpp)
# Its workbench serves HTTP and its saves are killed mid-write on the real clock: alone.
gtest_discover_tests(rgbt_annotation_tests DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE)

add_subdirectory(fuzz)

# Its own process: it replaces the global allocator to count every allocation. Sanitizers
# bring allocators of their own, so the asan preset leaves it out (RGBT_COUNT_ALLOCATIONS=OFF).
if(RGBT_COUNT_ALLOCATIONS)
  rgbt_test_program(rgbt_allocation_test GTest::gtest_main "rgbt_app;PkgConfig::HTTPLIB" unit/rig/allocation_test.cpp
                    unit/test_data.cpp)
  set(real_time_allocation_tests "RigLoopAllocations.*Console*")
  gtest_discover_tests(rgbt_allocation_test DISCOVERY_TIMEOUT 60
                       TEST_FILTER "-${real_time_allocation_tests}")
  gtest_discover_tests(rgbt_allocation_test DISCOVERY_TIMEOUT 60
                       TEST_FILTER "${real_time_allocation_tests}" PROPERTIES RUN_SERIAL TRUE)
endif()

rgbt_test_program(rgbt_benchmarks benchmark::benchmark_main "rgbt_app;PkgConfig::HTTPLIB"
  bench/calibration_bench.cpp bench/camera_bench.cpp bench/console_bench.cpp bench/eval_bench.cpp
  bench/tracker_bench.cpp)

# The command line's cases, each in its command's script: tests/cli/SCRIPT_tests.sh CASE.
function(rgbt_cli_tests script)
  foreach(cli_case IN LISTS ARGN)
    add_test(NAME cli.${cli_case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/${script}_tests.sh ${cli_case}
                     $<TARGET_FILE:rgbt-rig> ${RGBT_SHARED_DATA})
    set_tests_properties(cli.${cli_case} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
endfunction()
rgbt_cli_tests(eval eval-rgbt234 eval-named-trackers-ranked eval-bad-row eval-missing-dataset
               eval-ambiguous-input eval-long-term-set)
rgbt_cli_tests(track track-sequence track-sgt-weights track-unknown-tracker
               track-dataset-shards-and-resume track-reset-protocol)
rgbt_cli_tests(camera cameras-none camera-test-fake camera-test-recording)
rgbt_cli_tests(convert convert-round-trip convert-bad-input convert-overflowing-count convert-streams)
rgbt_cli_tests(run run-sim-virtual run-sim-thermal-boson640 run-sim-thermal-lepton-8hz
               run-thermal-size-refused run-sim-occlusion run-sighup run-number-ranges
               run-hardware-absent run-hardware-dry run-sigint run-rt-threads drift-while-turning)
rgbt_cli_tests(capture capture-session capture-killed capture-disk-full capture-append-refused
               capture-lock capture-segments symlink-loop)
rgbt_cli_tests(session session-interrupted session-repair-refuses)
rgbt_cli_tests(replay replay-console replay-deterministic replay-recorded-config)
rgbt_cli_tests(config config-check config-check-profiles config-check-ranges)
rgbt_cli_tests(calibrate calibrate-sim calibrate-offline align-pair)
rgbt_cli_tests(console console-ctl console-record-disk-full)
rgbt_cli_tests(annotate annotate-export)
# The console in headless Chromium through WebDriver (Debian's chromium, chromium-driver and
# python3-selenium; skipped without them), by Debian's own Python, which has the bindings; its
# screenshot is left in the build tree as the test's artefact.
add_test(NAME cli.console-browser
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/console_browser_test.py
                 $<TARGET_FILE:rgbt-rig> ${CMAKE_BINARY_DIR}/console-screenshot.png)
set_tests_properties(cli.console-browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180)
# The annotation workbench the same way, on a simulated capture: cut, drag two keyframes, fill,
# stage two, an attribute, export, and the dataset's files checked.
add_test(NAME cli.annotate-browser
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/annotate_browser_test.py
                 $<TARGET_FILE:rgbt-rig> ${CMAKE_BINARY_DIR}/annotation-screenshot.png)
set_tests_properties(cli.annotate-browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
# Builds a Release tree of its own for the package: minutes, not seconds.
add_test(NAME cli.package-deb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/package_tests.sh package-deb
                 $<TARGET_FILE:rgbt-rig> ${RGBT_SHARED_DATA})
set_tests_properties(cli.package-deb PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1500)
# The shipped unit's sandbox, rated by systemd-analyze (3.0 at most, each exposure explained),
# and CI's rule that a board step skips only when Debian's archive was unreachable.
add_test(NAME service.sandbox
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/service_sandbox_test.sh
                 ${PROJECT_SOURCE_DIR}/config/rgbt-rig.service $<TARGET_FILE:rgbt-rig>)
set_tests_properties(service.sandbox PROPERTIES SKIP_RETURN_CODE 77)
# The unit started by a systemd of its own (PID 1 of its namespaces, on an overlay of /): about
# 15 s; root only.
add_test(NAME service.sandbox-run
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/service-sandbox-run.sh $<TARGET_FILE:rgbt-rig>)
set_tests_properties(service.sandbox-run PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# The same in Debian's kernel under qemu (scripts/kernel-rig.sh), on its vivid cameras and
# gpio-sim chip, with the limits raised by that systemd: about 3 min under TCG.
add_test(NAME service.sandbox-kernel-devices
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/kernel-rig.sh bash
                 ${PROJECT_SOURCE_DIR}/scripts/service-sandbox-run.sh $<TARGET_FILE:rgbt-rig>)
set_tests_properties(service.sandbox-kernel-devices PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
add_test(NAME ci.board-skips
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/ci_step_test.sh ${PROJECT_SOURCE_DIR})
# Boots Debian's kernel under qemu (TCG) with vivid and gpio-sim: about a minute, plus one fetch
# and build of the kernel's packages into build/kernel-rig on the first run.
add_test(NAME cli.run-kernel-devices
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_tests.sh run-kernel-devices
                 $<TARGET_FILE:rgbt-rig> ${RGBT_SHARED_DATA})
set_tests_properties(cli.run-kernel-devices PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)

# SGT's instructions per frame on aarch64 (emulated) beside x86-64's, and the same boxes on both
# ISAs: two Release trees of its own, a few minutes.
add_test(NAME sgt.instructions-per-frame
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/instructions-per-frame.sh --frames 1,2
                 --build-root ${CMAKE_BINARY_DIR}/instructions-per-frame x86-64 aarch64)
set_tests_properties(sgt.instructions-per-frame PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1200)

# One formatter configuration for the tree: a file that drifts from it fails the build's tests.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  file(GLOB_RECURSE formatted_sources CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/app/*.cpp ${PROJECT_SOURCE_DIR}/app/*.h
       ${PROJECT_SOURCE_DIR}/base/*.cpp ${PROJECT_SOURCE_DIR}/base/*.h
       ${PROJECT_SOURCE_DIR}/calibration/*.cpp ${PROJECT_SOURCE_DIR}/calibration/*.h
       ${PROJECT_SOURCE_DIR}/drivers/*.cpp ${PROJECT_SOURCE_DIR}/drivers/*.h
       ${PROJECT_SOURCE_DIR}/eval/*.cpp ${PROJECT_SOURCE_DIR}/eval/*.h
       ${PROJECT_SOURCE_DIR}/rig/*.cpp ${PROJECT_SOURCE_DIR}/rig/*.h
       ${PROJECT_SOURCE_DIR}/operator/*.cpp ${PROJECT_SOURCE_DIR}/operator/*.h
       ${PROJECT_SOURCE_DIR}/rt/*.cpp ${PROJECT_SOURCE_DIR}/rt/*.h
       ${PROJECT_SOURCE_DIR}/tracker/*.cpp ${PROJECT_SOURCE_DIR}/tracker/*.h
       ${PROJECT_SOURCE_DIR}/tests/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.h)
  add_test(NAME format COMMAND ${CLANG_FORMAT} --dry-run -Werror ${formatted_sources})
endif()

# Each folder includes only the folders docs/architecture.md allows it, so no circle comes back.
add_test(NAME include-rules COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/include_rules.sh ${PROJECT_SOURCE_DIR})
# The check refuses upward includes planted in a copy of the tree: it can fail.
add_test(NAME include-rules-self-test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/include_rules.sh --self-test)
# Every relative link in README.md and docs/*.md names a file (and heading) that exists.
add_test(NAME doc-links COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/doc_links.py ${PROJECT_SOURCE_DIR})

# The scheduler-trace report on a written trace of known causes, and a short run under the
# kernel's trace (root and tracefs, else skipped).
add_test(NAME scripts.loop-trace-report
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/loop_trace_report_test.py
                 ${PROJECT_SOURCE_DIR}/scripts/loop_trace_report.py)
add_test(NAME cli.loop-trace
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_tests.sh loop-trace
                 $<TARGET_FILE:rgbt-rig> ${RGBT_SHARED_DATA})
set_tests_properties(cli.loop-trace PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The command line's and the service's tests run the rig in real time, or boot a kernel under
# qemu that does: alone, all but these, which run on the virtual clock or read and write files
# only, and the package's Release build, which only takes time. A new case runs alone until it
# is put here.
set(cli_cases_off_the_clock
    eval-rgbt234 eval-named-trackers-ranked eval-bad-row eval-missing-dataset track-sequence
    track-sgt-weights track-unknown-tracker track-dataset-shards-and-resume track-reset-protocol
    convert-round-trip convert-bad-input convert-streams run-sim-virtual run-sim-thermal-boson640
    run-sim-thermal-lepton-8hz run-thermal-size-refused run-sim-occlusion annotate-export
    capture-session capture-disk-full capture-append-refused capture-segments config-check
    config-check-profiles config-check-ranges run-number-ranges eval-ambiguous-input
    drift-while-turning calibrate-sim align-pair package-deb)
list(TRANSFORM cli_cases_off_the_clock PREPEND "cli.")
get_property(directory_tests DIRECTORY PROPERTY TESTS)
foreach(test_name IN LISTS directory_tests)
  if(test_name MATCHES "^(cli|service)\\." AND NOT test_name IN_LIST cli_cases_off_the_clock)
    set_tests_properties(${test_name} PROPERTIES RUN_SERIAL TRUE)
  endif()
endforeach()
