name: platform_slow_est
description: >-
  platform_slow with the poses a state estimator gives (odometry_noise model estimated, its defaults: sim/README.md, "Odometry").
seed: 21
duration: 30.0
burn_in: 2.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  random: {count: 18, kinds: [table, pillar, panel], layout: lab, group: 0.5, surround: 1.0,
           min_gap: 0.5, keep_clear: 1.2}
sensor:
  mount: {at: [0.0, 0.0, 1.0], rpy: [0, 0, 0]}
  keep_out: 1.0
  motion: {type: flight, points: [[0.6, 0, 1.0], [0.6, 0.6, 1.0], [0, 0.6, 1.0]], loop: true, speed: 0.3, max_accel: 1.0, hover: 0.03}
  odometry_noise: {model: estimated}
actors:
  - {kind: human, height: 1.78, speed: 1.3, path: {type: roam}}
  - {kind: human, height: 1.65, speed: 1.1, path: {type: roam}, start: 2.0}
  - {kind: human, height: 1.72, speed: 1.2, path: {type: roam}, start: 4.0}
  - {kind: quadcopter, max_speed: 3.0, altitude: [1.0, 2.2], wall_margin: 0.2, path: {type: roam}}
