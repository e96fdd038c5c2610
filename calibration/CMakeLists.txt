# calibration: collimator target detection, the IR → RGB alignment model and its checks,
# and the drift estimator that watches the alignment on live frames.
add_library(rgbt_calibration
  alignment_check.cpp
  alignment_estimator.cpp
  alignment_model.cpp
  collimator_target.cpp
  drift_monitor.cpp
  thermal_registration.cpp
  turn_compensation.cpp
)
target_include_directories(rgbt_calibration PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_calibration PUBLIC opencv_core Eigen3::Eigen PRIVATE opencv_imgproc)
rgbt_target_defaults(rgbt_calibration)
# At -O3 GCC 12 unrolls and versions the estimator's vectorised loops into slower code than at
# -O2: measured 10.3 ms against 5.9 ms a full-resolution estimate (BM_AlignmentEstimate*).
set_source_files_properties(alignment_estimator.cpp PROPERTIES COMPILE_OPTIONS -O2)

# The calibration on disk (YAML through base's reader): with the rig, not in the board core.
if(RGBT_BUILD_RIG)
  add_library(rgbt_calibration_file calibration_file.cpp)
  target_link_libraries(rgbt_calibration_file PUBLIC rgbt_calibration rgbt_base)
  rgbt_target_defaults(rgbt_calibration_file)
endif()
