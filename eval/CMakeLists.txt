# The benchmark that scores trackers: datasets, box files, metrics (MPR/MSR, A/R/EAO), reports,
# plots, sequence runs and the synthetic sequence maker. It builds on tracker/ and base/, and
# links none of OpenCV's tracking module.
add_library(rgbt_eval
  box_file.cpp
  dataset.cpp
  long_term.cpp
  long_term_cut.cpp
  metrics.cpp
  plots.cpp
  report.cpp
  reset_metrics.cpp
  results.cpp
  sequence_images.cpp
  sequence_run.cpp
  synthetic_sequence.cpp
)
target_include_directories(rgbt_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_eval PUBLIC opencv_core rgbt_base PRIVATE opencv_imgproc opencv_imgcodecs)
rgbt_target_defaults(rgbt_eval)
