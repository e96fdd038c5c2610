# The trackers (SGT, the OpenCV baselines, the registry by name) and the evaluation toolkit that
# scores trackers.
add_subdirectory(sgt)

add_library(rgbt_tracker
  baselines/opencv_trackers.cpp
  registry.cpp
)
target_include_directories(rgbt_tracker PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_tracker PUBLIC rgbt_sgt opencv_core PRIVATE opencv_imgproc opencv_tracking)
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
