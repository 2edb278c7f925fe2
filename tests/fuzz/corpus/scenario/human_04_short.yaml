name: human_04_short
description: One person among 4 obstacles for 15 s (a short paper-like case for CI).
seed: 202
duration: 15.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  random: {count: 4, kinds: [table, pillar, panel], min_gap: 0.5, keep_clear: 1.0}
sensor:
  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}
actors:
  - {kind: human, path: {type: random, goals: 10}}
