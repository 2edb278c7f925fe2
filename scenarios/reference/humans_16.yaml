name: humans_16
description: >-
  Two people walk among 16 tables, foam pillars and panels (Table I, 16 obstacles).
seed: 16
duration: 60.0
burn_in: 2.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  random: {count: 16, kinds: [table, pillar, panel], min_gap: 0.5, keep_clear: 1.0}
sensor:
  model: mid360
  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}   # on a quadcopter resting at the room centre
  motion: {type: static}
actors:
  - {kind: human, height: 1.78, speed: 1.3, path: {type: random, goals: 40}}
  - {kind: human, height: 1.65, speed: 1.1, path: {type: random, goals: 40}, start: 3.0}
