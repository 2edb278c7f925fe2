name: train_00_flight_fast
description: >-
  GridNet's training worlds with fast floor movers (an experiment, issue 35: models/recipe-fast.yaml): 3 people walk among 0 obstacles, the sensor flying a 1.2 m square at 0.7 m/s, heading fixed.
seed: 1
duration: 40.0
burn_in: 2.0
room:
  size: [10.0, 10.0, 3.0]
sensor:
  model: mid360
  mount: {at: [0.0, 0.0, 1.0], rpy: [0, 0, 0]}
  keep_out: 1.5
  motion: {type: flight, points: [[1.2, 0, 1.0], [1.2, 1.2, 1.0], [0, 1.2, 1.0]], loop: true, speed: 0.7, max_accel: 1.0, heading: fixed, hover: 0.03}
actors:
  - {kind: human, height: 1.87, speed: 0.8, squeeze: {within: 1.5, speed: 0.2}, path: {type: roam}}
  - {kind: human, height: 1.84, speed: 1.0, squeeze: {within: 1.5, speed: 0.2}, path: {type: roam}, start: 2.0}
  - {kind: human, height: 1.85, speed: 1.4, squeeze: {within: 1.5, speed: 0.2}, path: {type: roam}, start: 4.0}
  - {kind: box, size: [0.5, 0.4, 0.4], speed: 3.0, path: {type: random, goals: 60}, start: 1.0}
  - {kind: box, size: [0.3, 0.3, 0.3], speed: 5.0, path: {type: random, goals: 100}, start: 3.0}
