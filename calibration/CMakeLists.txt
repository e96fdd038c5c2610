# calibration: collimator target detection, the RGB-IR alignment model and its checks (to come).
add_library(rgbt_calibration INTERFACE)
target_include_directories(rgbt_calibration INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_calibration INTERFACE Eigen3::Eigen)
