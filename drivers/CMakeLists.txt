# drivers: cameras (V4L2 through a thin seam, an in-memory fake V4L2 device, file-backed
# cameras over image folders and raw containers, frame conversion and pairing).
# GPIO, the turntable and the simulated rig are still to come.
add_library(rgbt_drivers
  camera/fake_v4l2_io.cpp
  camera/frame_conversion.cpp
  camera/frame_pairing.cpp
  camera/pixel_format.cpp
  camera/raw_container.cpp
  camera/recorded_frames.cpp
  camera/recording_conversion.cpp
  camera/file_camera.cpp
  camera/v4l2_camera.cpp
  camera/v4l2_devices.cpp
  camera/v4l2_io.cpp
)
target_include_directories(rgbt_drivers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_drivers PUBLIC opencv_core rgbt_rt PRIVATE opencv_imgcodecs opencv_imgproc)
rgbt_target_defaults(rgbt_drivers)
