# The tracker library (interface, baselines) and the evaluation toolkit that scores trackers.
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
)
target_include_directories(rgbt_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_eval PUBLIC opencv_core opencv_imgproc opencv_imgcodecs)
rgbt_target_defaults(rgbt_eval)
