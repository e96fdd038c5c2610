# rt: clocks, the fixed-period loop, latency histograms, lock-free rings, RT set-up, sd_notify.
add_library(rgbt_rt STATIC rt_setup.cpp systemd_notify.cpp)
target_include_directories(rgbt_rt PUBLIC ${PROJECT_SOURCE_DIR})
rgbt_target_defaults(rgbt_rt)
