# The rig's hardware: a CCD camera and a thermal camera on V4L2, a stepper turntable on GPIO
# lines through libgpiod. Check it with `rgbt-rig config --check config/rig.yaml`, then
# `rgbt-rig run --config config/rig.yaml`. Keys left out keep the defaults of config/sim.yaml.
# A dry run of this same code without hardware: `device: fake` for a camera (the in-memory V4L2
# device) and `gpio: {backend: fake}` (fake lines over the simulated stepper).
# A relative calibration.file is taken from the working directory (/ under systemd), not from
# this file's folder.
rig: hardware
tracker: sgt
start_box: {x: 281, y: 181, w: 80, h: 120}  # where the target is when tracking starts (1-based)

loop:
  period_ms: 33.333
  skew_ms: 20
  thermal_max_age_ms: 60  # a slower thermal camera's frame is reused, moved for the turn, this long
  on_lost: hold          # the table while the tracker is unsure or has lost the target: hold, sweep
  sweep_rate_deg_s: 10   # a sweep's rate…
  sweep_span_deg: 30     # …and its span, centred where the target was last tracked
  rt:
    fifo_priority: 80   # needs LimitRTPRIO (config/rgbt-rig.service) or CAP_SYS_NICE
    lock_memory: true   # needs LimitMEMLOCK=infinity or CAP_IPC_LOCK
    cpu: 1              # keep the loop off the CPU that takes the USB interrupts
  capture_rt: {fifo_priority: 70, cpu: 0}
  step_rt: {fifo_priority: 85, cpu: 0}  # steps are short and must not wait for the loop

cameras:
  hfov_deg: 40          # the CCD's horizontal field of view: the servo's focal length
  visible:
    device: /dev/video0
    width: 640
    height: 480
    format: YUYV        # YUYV, UYVY, MJPG, GREY, RGB3 or BGR3
    fps: 30
    buffers: 4
  infrared:
    device: /dev/video1
    width: 640
    height: 480
    format: Y16         # raw 16-bit counts, mapped to 8 bits below
    fps: 30
    packing: plain      # or counts_below_picture: counts under a picture in one YUYV frame (docs/rig.md)
  thermal_mapping:
    mode: automatic     # or fixed, with low and high in counts
    low_percentile: 0.01
    high_percentile: 0.99
    smoothing: 0.1

gpio:
  backend: libgpiod     # or fake
  consumer: rgbt-rig
  step:      {chip: gpiochip0, offset: 17}
  dir:       {chip: gpiochip0, offset: 27}
  enable:    {chip: gpiochip0, offset: 22, active_low: true}  # wire a pull-up: disabled if we die
  limit_ccw: {chip: gpiochip0, offset: 5, active_low: true}
  limit_cw:  {chip: gpiochip0, offset: 6, active_low: true}
  home:      {chip: gpiochip0, offset: 13, active_low: true}
  estop:     {name: ESTOP, active_low: true}                  # or by the line's name

turntable:              # an A4988 at 1/16 steps through a 5:1 belt
  full_steps_per_turn: 200
  microsteps: 16
  gear_ratio: 5
  max_rate_deg_s: 60
  max_accel_deg_s2: 240
  soft_min_deg: -170
  soft_max_deg: 170
  step_pulse_ns: 2000   # A4988: at least 1000; DRV8825: at least 1900
  dir_setup_ns: 1000    # A4988: at least 200; DRV8825: at least 650
  homing_rate_deg_s: 10
  homing_direction: -1
  home_angle_deg: 0

servo:
  kp: 5
  ki: 6
  deadband_deg: 0.1
  min_confidence: 0.3
  hold_s: 0.5

calibration:            # docs/calibration.md
  file: /etc/rgbt-rig/calibration.yaml  # written by: rgbt-rig calibrate --config rig.yaml --out …
  tolerance_px: 1       # the start-up check refuses a rig whose alignment moved further
  max_age_days: 180     # …or whose calibration is older
  model: auto           # translation below 3 positions, else similarity; or affine
  frames: 10            # frames averaged per target position
  sweep_deg: [-8, 0, 8] # turntable angles to measure the collimator target at
  settle_s: 0.5         # after each move, before measuring
  target:
    shape: spot         # a heated pinhole; or cross (a reticle)
    polarity: bright    # or dark (a cold target, a black reticle)
    min_contrast_sigma: 8
    full_scale: 0       # the sensor's clipping level; 0: the pixel type's maximum
  drift_every: 150      # cycles between drift estimates while tracking; 0: never
  drift_smoothing: 0.2
  drift_search_px: 8
  drift_decimation: 1   # 2 costs a quarter but reads up to ~0.5 px of scene-dependent bias
  drift_max_motion_px: 0.1  # while the table turns faster, the two exposures see different scenes
console:                # the operator's console in a browser (docs/console.md)
  address: 127.0.0.1    # the loopback; 0.0.0.0 opens it to the network
  port: 0               # 0: none (--console ADDR:PORT serves it anyway); e.g. 8080
  view_fps: 10          # each live view's pictures a second, at most
  view_width: 640       # each live view's width, at most
  max_viewers: 4        # streams and status feeds at once; the next is refused (503)
  jog_rate_deg_s: 10
  token_file: /var/lib/rgbt-rig/console.token  # kept across restarts; made 0600 when absent
  read_only_without_token: false
  record_root: /var/lib/rgbt-rig/sessions  # where the console's recordings go
  cpu: 0                # the console's threads off the loop's CPU (loop.rt.cpu)
