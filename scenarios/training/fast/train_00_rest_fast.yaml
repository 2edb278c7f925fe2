name: train_00_rest_fast
description: >-
  GridNet's training worlds with fast floor movers (an experiment, issue 35: models/recipe-fast.yaml): 1 person walks among 0 obstacles, the sensor resting on a quadcopter at the room centre (the paper's setting).
seed: 1
duration: 40.0
burn_in: 2.0
room:
  size: [10.0, 10.0, 3.0]
sensor:
  model: mid360
  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}
  motion: {type: static}
actors:
  - {kind: human, height: 1.73, speed: 1.4, squeeze: {within: 1.5, speed: 0.2}, path: {type: roam}}
  - {kind: box, size: [0.5, 0.4, 0.4], speed: 3.0, path: {type: random, goals: 60}, start: 1.0}
  - {kind: box, size: [0.3, 0.3, 0.3], speed: 5.0, path: {type: random, goals: 100}, start: 3.0}
