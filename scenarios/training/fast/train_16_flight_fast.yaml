name: train_16_flight_fast
description: >-
  GridNet's training worlds with fast floor movers (an experiment, issue 35: models/recipe-fast.yaml): 4 people walk among 16 obstacles, the sensor flying a 0.8 m square at 0.7 m/s, heading path.
seed: 17
duration: 40.0
burn_in: 2.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  random: {count: 16, kinds: [table, pillar, panel], layout: lab, group: 0.5, surround: 1.0,
           min_gap: 0.5, keep_clear: 2.0}
sensor:
  model: mid360
  mount: {at: [0.0, 0.0, 1.0], rpy: [0, 0, 0]}
  keep_out: 1.1
  motion: {type: flight, points: [[0.8, 0, 1.0], [0.8, 0.8, 1.0], [0, 0.8, 1.0]], loop: true, speed: 0.7, max_accel: 1.0, heading: path, hover: 0.03}
actors:
  - {kind: human, height: 1.87, speed: 0.9, squeeze: {within: 1.5, speed: 0.2}, path: {type: roam}}
  - {kind: human, height: 1.67, speed: 1.5, squeeze: {within: 1.5, speed: 0.2}, path: {type: roam}, start: 2.0}
  - {kind: human, height: 1.75, speed: 0.8, squeeze: {within: 1.5, speed: 0.2}, path: {type: roam}, start: 4.0}
  - {kind: human, height: 1.55, speed: 1.3, squeeze: {within: 1.5, speed: 0.2}, path: {type: roam}, start: 6.0}
  - {kind: box, size: [0.5, 0.4, 0.4], speed: 3.0, path: {type: random, goals: 60}, start: 1.0}
  - {kind: box, size: [0.3, 0.3, 0.3], speed: 5.0, path: {type: random, goals: 100}, start: 3.0}
