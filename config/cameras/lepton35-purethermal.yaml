# Camera profile: a FLIR Lepton 3.5 behind a PureThermal board (UVC) as the thermal camera.
# Copy the `cameras.infrared` block into config/rig.yaml; check with `rgbt-rig config --check`.
# Lepton 3.5: 160 x 120 microbolometer, 57 deg horizontal field of view, frames at about 8.7 Hz
# (under 9 Hz, the export limit); the PureThermal's UVC descriptor offers Y16 at 9 fps.
# Radiometric TLinear mode: Y16 counts are kelvin x 100 (resolution 0.01 K, the datasheet's
# telemetry row C word 49), so the fixed mapping is set in degrees Celsius: 0 C .. 40 C are read
# as 27315 .. 31315 counts.
rig: hardware
cameras:
  infrared:
    device: /dev/video1
    width: 160
    height: 120
    format: Y16
    fps: 9
  thermal_mapping:
    mode: fixed
    counts: kelvin_x100  # TLinear
    low_c: 0
    high_c: 40
