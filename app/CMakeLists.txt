# The rgbt-rig executable: the composition root; its subcommands form a library the tests share.

# The operator's pages (the console's, the annotation workbench's), compiled in as bytes: the
# binary serves them and nothing else.
function(rgbt_embed_page function)
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${function}.cpp
    COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${function}.cpp
            "-DFILES=${ARGN}" -DFUNCTION=${function}
            -P ${PROJECT_SOURCE_DIR}/cmake/embed_console_assets.cmake
    DEPENDS ${ARGN} ${PROJECT_SOURCE_DIR}/cmake/embed_console_assets.cmake
    COMMENT "Embedding the pages of ${function}"
    VERBATIM)
endfunction()
set(pages ${CMAKE_CURRENT_SOURCE_DIR})
# operator.js, the token and the calls, is both pages' own.
rgbt_embed_page(console_assets ${pages}/console/assets/index.html ${pages}/console/assets/console.js
  ${pages}/console/assets/console.css ${pages}/console/assets/operator.js)
rgbt_embed_page(workbench_assets ${pages}/annotation/assets/index.html
  ${pages}/annotation/assets/workbench.js ${pages}/annotation/assets/workbench.css
  ${pages}/console/assets/operator.js)

add_library(rgbt_app STATIC
  annotate_command.cpp
  annotation/attribute_suggestions.cpp
  annotation/dataset_export.cpp
  annotation/keyframe_fill.cpp
  annotation/sequence_annotation.cpp
  annotation/workbench.cpp
  calibrate_command.cpp
  calibration_file.cpp
  camera_commands.cpp
  camera_profiles.cpp
  capture_thread.cpp
  console/console.cpp
  console/operator_server.cpp
  console/console_settings.cpp
  console/console_status.cpp
  console/ctl_command.cpp
  console/recording_switch.cpp
  console/view_encoder.cpp
  console/view_frames.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/console_assets.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/workbench_assets.cpp
  convert_command.cpp
  demo_command.cpp
  hardware_rig.cpp
  input_limits.cpp
  eval_command.cpp
  loop_report.cpp
  loop_runner.cpp
  make_sequence_command.cpp
  replay_command.cpp
  rig_alignment.cpp
  rig_config.cpp
  rig_loop.cpp
  run_command.cpp
  session_command.cpp
  session_folder.cpp
  session_recorder.cpp
  simulated_rig.cpp
  track_command.cpp
  thermal_reuse.cpp
  tracking_job.cpp
  weight_maps.cpp
  yaml_reader.cpp
)
target_include_directories(rgbt_app PUBLIC ${PROJECT_SOURCE_DIR} ${CLI11_INCLUDE_DIR})
target_link_libraries(rgbt_app PUBLIC rgbt_eval rgbt_tracker rgbt_base rgbt_rt rgbt_drivers rgbt_calibration
  PRIVATE yaml-cpp PkgConfig::HTTPLIB Eigen3::Eigen)
target_compile_definitions(rgbt_app PRIVATE
  RGBT_DEFAULT_DATA="${PROJECT_SOURCE_DIR}/../shared/data" RGBT_VERSION="${PROJECT_VERSION}")
rgbt_target_defaults(rgbt_app)

add_executable(rgbt-rig main.cpp)
target_link_libraries(rgbt-rig PRIVATE rgbt_app)
target_compile_definitions(rgbt-rig PRIVATE RGBT_VERSION="${PROJECT_VERSION}")
rgbt_target_defaults(rgbt-rig)
