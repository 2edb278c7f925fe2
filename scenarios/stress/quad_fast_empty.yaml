name: quad_fast_empty
description: >-
  A quadcopter flies at up to 5 m/s with 8 m/s^2 turns in the empty room: few returns per scan,
  each smeared across the scan.
seed: 104
duration: 30.0
room:
  size: [10.0, 10.0, 3.0]
sensor:
  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}
actors:
  - {kind: quadcopter, max_speed: 5.0, max_accel: 8.0, altitude: [0.8, 2.2], path: {type: random, goals: 40}}
