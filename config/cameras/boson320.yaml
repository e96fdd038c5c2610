# Camera profile: a FLIR Boson 320 (USB, UVC) as the thermal camera.
# Boson 320: 320 x 256 at 12 um pitch, Y16 at 60 Hz (the 9 Hz export model: set fps 9). Its
# field of view follows from the lens: 2 atan(320 x 12 um / 2 / f), 34 deg with the 6.3 mm lens
# (50 deg with 4.3 mm). Copy the `cameras.infrared` block into config/rig.yaml.
rig: hardware
cameras:
  infrared:
    device: /dev/video1
    width: 320
    height: 256
    format: Y16
    fps: 60
  thermal_mapping:
    mode: automatic   # Y16 without radiometry: counts, stretched between percentiles
    low_percentile: 0.01
    high_percentile: 0.99
