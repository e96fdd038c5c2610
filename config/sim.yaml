# The simulated rig: what `rgbt-rig run` uses with no --config, written out. Every key is
# optional; an unknown key is an error (`rgbt-rig config --check config/sim.yaml`).
# A relative path (calibration.file, sim.pairs_folder) is taken from the working directory,
# not from this file's folder.
rig: sim
tracker: sgt
loop:
  period_ms: 33.333
  skew_ms: 20            # a CCD and a thermal frame further apart are not a pair
  thermal_max_age_ms: 60  # an older thermal frame is not reused: the band has no weight
  phase_ms: 15           # the first deadline after the cameras start
  camera_stall_ms: 1000  # no frame this long: the turntable is disabled
  degrade_after_misses: 3   # overruns within the last second: track every other cycle
  stop_after_misses: 10     # … and from this many, the turntable is stopped
  on_lost: hold          # the table while the tracker is unsure or has lost the target: hold, sweep
  sweep_rate_deg_s: 10   # a sweep's rate…
  sweep_span_deg: 30     # …and its span, centred where the target was last tracked
  rt: {fifo_priority: 0, lock_memory: false, cpu: -1}  # the loop thread
  capture_rt: {fifo_priority: 0, cpu: -1}               # each capture thread
  step_rt: {fifo_priority: 0, cpu: -1}                  # the turntable's step thread
turntable:
  full_steps_per_turn: 200
  microsteps: 16
  gear_ratio: 5
  max_rate_deg_s: 60
  max_accel_deg_s2: 240
  soft_min_deg: -170
  soft_max_deg: 170
  step_pulse_ns: 2000
  dir_setup_ns: 1000
  homing_rate_deg_s: 10
  homing_direction: -1
  home_angle_deg: 0
servo: {kp: 5, ki: 6, deadband_deg: 0.1, max_rate_deg_s: 60, max_accel_deg_s2: 240,
        min_confidence: 0.3, hold_s: 0.5}
sim:
  width: 640
  height: 480
  seed: 1
  pairs_folder: ""       # e.g. ../shared/data/roadscene: a scene from real aligned pairs
  start_angle_deg: 7
  hfov_deg: 40
  thermal_width: 0       # the thermal camera's own frame (0: the CCD's), e.g. 160 x 120
  thermal_height: 0
  thermal_fps: 30        # need not be whole: 8.7 for a Lepton
  thermal_hfov_deg: 0    # its lens (0: the CCD's), e.g. 50 for a Boson 640 with 14 mm
  misalign_x_px: 0       # the thermal camera's lens offset, its pixels; not 0: calibrate first
  misalign_y_px: 0
  thermal_lag_ms: 0      # free-running cameras expose apart: e.g. 8 for a thermal camera 8 ms late
  dropout_probability: 0
  collimator_bearing_deg: 0  # where `rgbt-rig calibrate` finds the simulated collimator
  collimator_row: 0.45
calibration:            # docs/calibration.md
  file: ""              # none: the simulated cameras are aligned by construction
  tolerance_px: 1
  max_age_days: 180
  model: auto           # translation below 3 positions, else similarity; or affine
  frames: 10
  sweep_deg: []         # e.g. [-8, 0, 8]: three target positions
  settle_s: 0.5
  target: {shape: spot, polarity: bright, min_contrast_sigma: 8}
  drift_every: 150
  drift_smoothing: 0.2
  drift_search_px: 8
  drift_decimation: 1
  drift_max_motion_px: 0.1
