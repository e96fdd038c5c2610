# The rgbt-rig executable: the composition root; its subcommands form a library the tests share.

add_library(rgbt_app STATIC
  annotate_command.cpp
  calibrate_command.cpp
  camera_commands.cpp
  camera_profiles.cpp
  convert_command.cpp
  ctl_command.cpp
  demo_command.cpp
  input_limits.cpp
  eval_command.cpp
  make_sequence_command.cpp
  replay_command.cpp
  rig_console.cpp
  rig_config.cpp
  run_command.cpp
  session_command.cpp
  track_command.cpp
  tracking_job.cpp
  weight_maps.cpp
)
target_include_directories(rgbt_app PUBLIC ${PROJECT_SOURCE_DIR} ${CLI11_INCLUDE_DIR})
target_link_libraries(rgbt_app PUBLIC rgbt_operator rgbt_rig rgbt_eval rgbt_tracker rgbt_calibration_file
  rgbt_base rgbt_rt rgbt_drivers rgbt_calibration PRIVATE yaml-cpp PkgConfig::HTTPLIB Eigen3::Eigen)
target_compile_definitions(rgbt_app PRIVATE
  RGBT_DEFAULT_DATA="${PROJECT_SOURCE_DIR}/../shared/data" RGBT_VERSION="${PROJECT_VERSION}")
rgbt_target_defaults(rgbt_app)

add_executable(rgbt-rig main.cpp)
target_link_libraries(rgbt-rig PRIVATE rgbt_app)
target_compile_definitions(rgbt-rig PRIVATE RGBT_VERSION="${PROJECT_VERSION}")
rgbt_target_defaults(rgbt-rig)
