name: train_16_rest_fast
description: >-
  GridNet's training worlds with fast floor movers (an experiment, issue 35: models/recipe-fast.yaml): 2 people walk among 16 obstacles, the sensor resting on a quadcopter at the room centre (the paper's setting).
seed: 17
duration: 40.0
burn_in: 2.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  random: {count: 16, kinds: [table, pillar, panel], layout: lab, group: 0.5, surround: 1.0,
           min_gap: 0.5, keep_clear: 0.8}
sensor:
  model: mid360
  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}
  motion: {type: static}
actors:
  - {kind: human, height: 1.74, speed: 1.6, squeeze: {within: 1.5, speed: 0.2}, path: {type: roam}}
  - {kind: human, height: 1.73, speed: 0.9, squeeze: {within: 1.5, speed: 0.2}, path: {type: roam}, start: 2.0}
  - {kind: box, size: [0.5, 0.4, 0.4], speed: 3.0, path: {type: random, goals: 60}, start: 1.0}
  - {kind: box, size: [0.3, 0.3, 0.3], speed: 5.0, path: {type: random, goals: 100}, start: 3.0}
