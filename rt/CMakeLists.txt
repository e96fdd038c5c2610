# rt: clocks, the fixed-period loop, latency accounting, lock-free rings (built by the rig-loop issue).
add_library(rgbt_rt INTERFACE)
target_include_directories(rgbt_rt INTERFACE ${PROJECT_SOURCE_DIR})
