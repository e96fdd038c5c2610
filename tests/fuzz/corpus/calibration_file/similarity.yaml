# rgbt-rig alignment calibration: maps thermal (infrared) pixels onto CCD (visible) pixels,
# visible = matrix · [x_ir, y_ir, 1]. Made by `rgbt-rig calibrate`.
model: similarity
matrix: [[0.998, -0.05, 3.5], [0.05, 0.998, -2.25]]
dx: 0.0014185
dy: -0.00222272
rms_px: 0
size: [640, 480]
created: 2026-12-17T09:44:40Z
visible_camera: "simulated CCD"
infrared_camera: "simulated thermal camera"
software_version: "0.1.0"
points:
  - {infrared: [319.4999, 215.9994], visible: [319.5013, 215.9971], residual_px: 0, frames: 10, spread_px: 0.0144949, table_deg: 0}
