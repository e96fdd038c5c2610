# Camera profile: a UVC CCD (webcam class) at 1280 x 720 as the visible camera.
# Uncompressed YUYV at 1280 x 720 is 55 MB/s at 30 fps, more than USB 2.0's bulk rate, so UVC
# cameras offer it at 30 fps as MJPG only. Set cameras.hfov_deg to the lens's field of view.
rig: hardware
cameras:
  visible:
    device: /dev/video0
    width: 1280
    height: 720
    format: MJPG
    fps: 30
    buffers: 4
