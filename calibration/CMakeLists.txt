# calibration: collimator target detection, the IR → RGB alignment model and its checks,
# and the drift estimator that watches the alignment on live frames.
add_library(rgbt_calibration
  alignment_check.cpp
  alignment_estimator.cpp
  alignment_model.cpp
  collimator_target.cpp
  drift_monitor.cpp
  thermal_registration.cpp
)
target_include_directories(rgbt_calibration PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_calibration PUBLIC opencv_core Eigen3::Eigen PRIVATE opencv_imgproc)
rgbt_target_defaults(rgbt_calibration)
