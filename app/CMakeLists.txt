# The rgbt-rig executable: the composition root and its subcommands.
add_executable(rgbt-rig
  main.cpp
  eval_command.cpp
)
target_include_directories(rgbt-rig PRIVATE ${PROJECT_SOURCE_DIR} ${CLI11_INCLUDE_DIR})
target_link_libraries(rgbt-rig PRIVATE rgbt_eval)
target_compile_definitions(rgbt-rig PRIVATE RGBT_VERSION="${PROJECT_VERSION}")
rgbt_target_defaults(rgbt-rig)
