# Camera profile: a generic 256 x 192 USB thermal core that offers Y16 over UVC at 25 Hz.
# 12 um pitch behind a 3.2 mm lens: 2 atan(256 x 12 um / 2 / 3.2 mm) = 51 deg. A core that sends
# one YUYV frame of 256 x 384 instead, picture above and counts below, is
# usb-core-256x192-counts.yaml. Copy the `cameras.infrared` block into config/rig.yaml.
rig: hardware
cameras:
  infrared:
    device: /dev/video1
    width: 256
    height: 192
    format: Y16
    fps: 25
  thermal_mapping:
    mode: automatic
    low_percentile: 0.01
    high_percentile: 0.99
