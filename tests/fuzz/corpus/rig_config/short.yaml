rig: sim
tracker: sgt
servo: {kp: 5, max_rate_deg_s: 60}
sim: {width: 320, height: 240, seed: 3}
