# rig: the real-time pipeline (the loop, capture threads, thermal reuse, the runner and its
# report, sessions recorded and read) and the rigs it runs on: hardware, simulated and replay.
add_library(rgbt_rig STATIC
  capture_thread.cpp
  cycle_topic.cpp
  hardware_rig.cpp
  loop_report.cpp
  loop_runner.cpp
  recording_switch.cpp
  replay_rig.cpp
  rig_controls.cpp
  rig_alignment.cpp
  rig_loop.cpp
  rig_pipeline.cpp
  session_folder.cpp
  session_recorder.cpp
  target_wait.cpp
  simulated_rig.cpp
  thermal_reuse.cpp
)
target_include_directories(rgbt_rig PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_rig PUBLIC rgbt_tracker rgbt_calibration_file rgbt_calibration rgbt_drivers
  rgbt_rt rgbt_base PRIVATE opencv_imgcodecs opencv_imgproc)
# A session and a calibration say which build wrote them.
target_compile_definitions(rgbt_rig PRIVATE RGBT_VERSION="${PROJECT_VERSION}")
rgbt_target_defaults(rgbt_rig)
