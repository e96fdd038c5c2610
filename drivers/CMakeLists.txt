# drivers: cameras (V4L2 through a thin seam, an in-memory fake V4L2 device, file-backed
# cameras over image folders and raw containers, frame conversion and pairing), GPIO lines
# (libgpiod) and the simulated rig; and beneath them rgbt_control, the turntable's logic.

# The turntable's control without a device: the GPIO lines' names and their traced fake, the
# stepper driver's step planning, homing, limits and e-stop, the visual servo, and the simulated
# stepper. No libgpiod, no OpenCV: built for the boards' core tests too.
add_library(rgbt_control
  gpio/fake_gpio.cpp
  gpio/gpio_lines.cpp
  sim/turntable_plant.cpp
  turntable/turntable.cpp
  turntable/visual_servo.cpp
)
target_include_directories(rgbt_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_control PUBLIC rgbt_rt)
rgbt_target_defaults(rgbt_control)
if(NOT RGBT_BUILD_RIG)
  return()
endif()

if(GPIOD_VERSION VERSION_GREATER_EQUAL 2)
  set(rgbt_libgpiod_flavour gpio/libgpiod_v2_lines.cpp)
else()
  set(rgbt_libgpiod_flavour gpio/libgpiod_v1_lines.cpp)
endif()
add_library(rgbt_drivers
  camera/fake_v4l2_io.cpp
  camera/frame_conversion.cpp
  camera/pixel_format.cpp
  camera/raw_container.cpp
  camera/recorded_frames.cpp
  camera/recording_conversion.cpp
  camera/counts_camera.cpp
  camera/file_camera.cpp
  camera/open_camera.cpp
  camera/v4l2_camera.cpp
  camera/v4l2_devices.cpp
  camera/v4l2_io.cpp
  gpio/open_gpio.cpp
  ${rgbt_libgpiod_flavour}
  sim/scene.cpp
  sim/sim_camera.cpp
  sim/simulator.cpp
)
target_include_directories(rgbt_drivers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rgbt_drivers PUBLIC rgbt_control opencv_core rgbt_rt PRIVATE rgbt_base opencv_imgcodecs opencv_imgproc PkgConfig::GPIOD)
rgbt_target_defaults(rgbt_drivers)
