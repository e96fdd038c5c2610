# Camera profile: a FLIR Boson 640 (USB, UVC) as the thermal camera.
# Boson 640: 640 x 512 at 12 um pitch, Y16 at 60 Hz (the 9 Hz export model: set fps 9). Its
# field of view follows from the lens: 2 atan(640 x 12 um / 2 / f), 50 deg with the 8.7 mm lens
# (32 deg with 14 mm). Copy the `cameras.infrared` block into config/rig.yaml.
rig: hardware
cameras:
  infrared:
    device: /dev/video1
    width: 640
    height: 512
    format: Y16
    fps: 60
  thermal_mapping:
    mode: automatic
    low_percentile: 0.01
    high_percentile: 0.99
