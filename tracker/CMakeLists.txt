# The tracker library (interface, OpenCV baselines) and the evaluation toolkit that scores trackers.
add_library(rgbt_tracker
  baselines/opencv_trackers.cpp
  registry.cpp
  sgt/graph_model.cpp
  sgt/region_features.cpp
  sgt/sgt_tracker.cpp
  sgt/structured_svm.cpp
)
target_include_directories(rgbt_tracker PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_tracker PUBLIC opencv_core Eigen3::Eigen PRIVATE opencv_imgproc opencv_tracking)
# Eigen's allocation guard: with it a test can forbid Eigen to allocate (asserts in Debug builds).
target_compile_definitions(rgbt_tracker PUBLIC EIGEN_RUNTIME_NO_MALLOC)
rgbt_target_defaults(rgbt_tracker)

add_library(rgbt_eval
  eval/atomic_file.cpp
  eval/box_file.cpp
  eval/dataset.cpp
  eval/json.cpp
  eval/metrics.cpp
  eval/plots.cpp
  eval/report.cpp
  eval/reset_metrics.cpp
  eval/results.cpp
  eval/sequence_images.cpp
  eval/sequence_run.cpp
  eval/synthetic_sequence.cpp
)
target_include_directories(rgbt_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_eval PUBLIC opencv_core PRIVATE opencv_imgproc opencv_imgcodecs)
rgbt_target_defaults(rgbt_eval)
