# drivers: cameras (V4L2 through a thin seam, an in-memory fake V4L2 device, file-backed
# cameras over image folders and raw containers, frame conversion and pairing).
# GPIO lines (libgpiod, file-backed fake) and the stepper turntable over them.
if(GPIOD_VERSION VERSION_GREATER_EQUAL 2)
  set(rgbt_libgpiod_flavour gpio/libgpiod_v2_lines.cpp)
else()
  set(rgbt_libgpiod_flavour gpio/libgpiod_v1_lines.cpp)
endif()
add_library(rgbt_drivers
  camera/fake_v4l2_io.cpp
  camera/frame_conversion.cpp
  camera/frame_pairing.cpp
  camera/pixel_format.cpp
  camera/raw_container.cpp
  camera/recorded_frames.cpp
  camera/recording_conversion.cpp
  camera/counts_camera.cpp
  camera/file_camera.cpp
  camera/v4l2_camera.cpp
  camera/v4l2_devices.cpp
  camera/v4l2_io.cpp
  gpio/fake_gpio.cpp
  gpio/gpio_lines.cpp
  ${rgbt_libgpiod_flavour}
  sim/scene.cpp
  sim/sim_camera.cpp
  sim/sim_rig.cpp
  sim/turntable_plant.cpp
  turntable/turntable.cpp
  turntable/visual_servo.cpp
)
target_include_directories(rgbt_drivers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_drivers PUBLIC opencv_core rgbt_rt PRIVATE rgbt_base opencv_imgcodecs opencv_imgproc PkgConfig::GPIOD)
rgbt_target_defaults(rgbt_drivers)
