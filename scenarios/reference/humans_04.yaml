name: humans_04
description: >-
  One person walks among 4 obstacles (the paper's Table I, 4 obstacles).
seed: 4
duration: 60.0
burn_in: 2.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  random: {count: 4, kinds: [table, pillar, panel], min_gap: 0.5, keep_clear: 1.0}
sensor:
  model: mid360
  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}   # on a quadcopter resting at the room centre
  motion: {type: static}
actors:
  - {kind: human, height: 1.78, speed: 1.3, path: {type: random, goals: 40}}
