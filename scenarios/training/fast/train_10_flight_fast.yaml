name: train_10_flight_fast
description: >-
  GridNet's training worlds with fast floor movers (an experiment, issue 35: models/recipe-fast.yaml): 1 person walks among 10 obstacles, the sensor flying a 1.0 m square at 1.0 m/s, heading fixed.
seed: 11
duration: 40.0
burn_in: 2.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  random: {count: 10, kinds: [table, pillar, panel], layout: lab, group: 0.5, surround: 1.0,
           min_gap: 0.5, keep_clear: 2.2}
sensor:
  model: mid360
  mount: {at: [0.0, 0.0, 1.0], rpy: [0, 0, 0]}
  keep_out: 1.3
  motion: {type: flight, points: [[1.0, 0, 1.0], [1.0, 1.0, 1.0], [0, 1.0, 1.0]], loop: true, speed: 1.0, max_accel: 1.0, heading: fixed, hover: 0.03}
actors:
  - {kind: human, height: 1.85, speed: 0.8, squeeze: {within: 1.5, speed: 0.2}, path: {type: roam}}
  - {kind: box, size: [0.5, 0.4, 0.4], speed: 3.0, path: {type: random, goals: 60}, start: 1.0}
  - {kind: box, size: [0.3, 0.3, 0.3], speed: 5.0, path: {type: random, goals: 100}, start: 3.0}
