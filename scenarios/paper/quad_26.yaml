name: quad_26
description: >-
  The paper's quadcopter experiment among 26 obstacles: an X500-class quadcopter flies fast,
  aggressive paths (up to 5 m/s) between tables, pillars and panels; the sensor rests at the
  room centre.
seed: 26
duration: 60.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  random: {count: 26, kinds: [table, pillar, panel], min_gap: 0.4, keep_clear: 1.0}
sensor:
  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}
  motion: {type: static}
actors:
  - kind: quadcopter
    max_speed: 5.0
    max_accel: 8.0
    altitude: [0.8, 2.2]
    path: {type: random, goals: 40}
