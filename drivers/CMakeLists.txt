# drivers: V4L2 and fake cameras, libgpiod and fake GPIO, the turntable, the simulated rig (to come).
add_library(rgbt_drivers INTERFACE)
target_include_directories(rgbt_drivers INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_drivers INTERFACE PkgConfig::GPIOD)
