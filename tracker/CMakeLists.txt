# The trackers: SGT, the OpenCV baselines and the registry by name.
add_subdirectory(sgt)

add_library(rgbt_tracker
  baselines/opencv_trackers.cpp
  registry.cpp
)
target_include_directories(rgbt_tracker PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_tracker PUBLIC rgbt_sgt opencv_core PRIVATE opencv_imgproc opencv_tracking)
rgbt_target_defaults(rgbt_tracker)
