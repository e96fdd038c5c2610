# Fuzz targets, one per parser (docs/robustness.md). With RGBT_FUZZ (clang, scripts/fuzz.sh)
# each links libFuzzer; in an ordinary build each is a plain program, and CTest replays through
# it its seed corpus and every crash input found so far.
# Each target with the one library holding its parser, so each builds without the rest.
set(fuzz_targets raw_container:rgbt_drivers v4l2_negotiation:rgbt_drivers box_rows:rgbt_eval
                 session_folder:rgbt_app rig_config:rgbt_app calibration_file:rgbt_app)
add_custom_target(fuzz-targets)
foreach(entry IN LISTS fuzz_targets)
  string(REPLACE ":" ";" entry ${entry})
  list(GET entry 0 target)
  list(GET entry 1 library)
  set(program fuzz_${target})
  add_executable(${program} ${target}_fuzz.cpp fuzz_input.cpp)
  target_include_directories(${program} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${program} PRIVATE ${library} rgbt_base)
  rgbt_target_defaults(${program})
  add_dependencies(fuzz-targets ${program})
  if(RGBT_FUZZ)
    target_link_options(${program} PRIVATE -fsanitize=fuzzer)
    continue()
  endif()
  target_sources(${program} PRIVATE replay_main.cpp)
  add_test(NAME fuzz-replay.${target}
           COMMAND ${program} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}
                   ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${target})
endforeach()
