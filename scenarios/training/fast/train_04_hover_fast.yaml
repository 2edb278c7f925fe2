name: train_04_hover_fast
description: >-
  GridNet's training worlds with fast floor movers (an experiment, issue 35: models/recipe-fast.yaml): 1 person walks among 4 obstacles, the sensor's quadcopter holding position at 1 m (5 cm RMS wander).
seed: 5
duration: 40.0
burn_in: 2.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  random: {count: 4, kinds: [table, pillar, panel], layout: lab, group: 0.5, surround: 1.0,
           min_gap: 0.5, keep_clear: 1.2}
sensor:
  model: mid360
  mount: {at: [0.0, 0.0, 1.0], rpy: [0, 0, 0]}
  keep_out: 1.0
  motion: {type: flight, hover: 0.05}
actors:
  - {kind: human, height: 1.86, speed: 1.1, squeeze: {within: 1.5, speed: 0.2}, path: {type: roam}}
  - {kind: box, size: [0.5, 0.4, 0.4], speed: 3.0, path: {type: random, goals: 60}, start: 1.0}
  - {kind: box, size: [0.3, 0.3, 0.3], speed: 5.0, path: {type: random, goals: 100}, start: 3.0}
