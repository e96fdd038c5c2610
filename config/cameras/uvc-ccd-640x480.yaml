# Camera profile: a UVC CCD (webcam class) at 640 x 480 as the visible camera.
# USB 2.0 carries uncompressed YUYV at this size at 30 fps. Its field of view is the lens's:
# measure it (or take the maker's figure) and set cameras.hfov_deg, the servo's focal length.
rig: hardware
cameras:
  visible:
    device: /dev/video0
    width: 640
    height: 480
    format: YUYV
    fps: 30
    buffers: 4
