# drivers: cameras (V4L2 through a thin seam, an in-memory fake V4L2 device, frame conversion).
# GPIO, the turntable and the simulated rig are still to come.
add_library(rgbt_drivers
  camera/fake_v4l2_io.cpp
  camera/frame_conversion.cpp
  camera/frame_pairing.cpp
  camera/image_folder_camera.cpp
  camera/v4l2_camera.cpp
  camera/v4l2_devices.cpp
  camera/v4l2_io.cpp
)
target_include_directories(rgbt_drivers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_drivers PUBLIC opencv_core rgbt_rt PRIVATE opencv_imgcodecs)
rgbt_target_defaults(rgbt_drivers)
