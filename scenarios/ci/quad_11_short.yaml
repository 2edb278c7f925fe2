name: quad_11_short
description: >-
  A quadcopter at up to 4 m/s among 11 obstacles for 15 s, roaming (it keeps moving: a random
  path's quadcopter could stall and hover still, and a still quadcopter is static to the MOS).
seed: 203
duration: 15.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  random: {count: 11, kinds: [table, pillar, panel], min_gap: 0.5, keep_clear: 1.0}
sensor:
  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}
actors:
  - {kind: quadcopter, max_speed: 4.0, max_accel: 8.0, path: {type: roam}}
