name: quad_26
description: >-
  A quadcopter flies fast among 26 obstacles (Table II, 26 obstacles).
seed: 26
duration: 60.0
burn_in: 2.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  random: {count: 26, kinds: [table, pillar, panel], min_gap: 0.35, keep_clear: 1.0}
sensor:
  model: mid360
  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}   # on a quadcopter resting at the room centre
  motion: {type: static}
actors:
  - kind: quadcopter
    max_speed: 5.0
    max_accel: 8.0
    altitude: [0.8, 2.2]
    path: {type: random, goals: 60}
