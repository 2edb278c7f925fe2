name: hovering_sensor
description: >-
  The sensor's quadcopter hovers (5 cm sway, slow yaw) instead of resting, while two people walk
  among 11 obstacles: the detector must de-skew and compensate its own motion.
seed: 106
duration: 30.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  random: {count: 11, kinds: [table, pillar, panel], min_gap: 0.5, keep_clear: 1.0}
sensor:
  mount: {at: [0.0, 0.0, 1.2], rpy: [0, 0, 0]}
  motion: {type: hover, amplitude: 0.05}
  odometry_noise: {velocity_sigma: 0.02}
actors:
  - {kind: human, path: {type: random, goals: 20}}
  - {kind: human, speed: 1.0, path: {type: random, goals: 20}, start: 2.0}
