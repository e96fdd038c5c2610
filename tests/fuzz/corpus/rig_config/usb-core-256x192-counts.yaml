# Camera profile: a 256 x 192 USB thermal core that sends one YUYV frame of 256 x 384 over UVC at
# 25 Hz, a false-colour picture in the upper half and the sensor's 16-bit counts, little-endian,
# in the lower (as many such cores do). The rig reads the lower half as Y16 256 x 192 frames
# (packing: counts_below_picture) and maps its counts as any Y16 camera's. 12 um pitch behind a
# 3.2 mm lens: 2 atan(256 x 12 um / 2 / 3.2 mm) = 51 deg. Copy the `cameras.infrared` block into
# config/rig.yaml.
rig: hardware
cameras:
  infrared:
    device: /dev/video1
    width: 256
    height: 192
    format: Y16
    fps: 25
    packing: counts_below_picture
  thermal_mapping:
    mode: automatic
    low_percentile: 0.01
    high_percentile: 0.99
