name: humans_04
description: >-
  One person walks among 4 obstacles (the paper's Table I, 4 obstacles).
seed: 4
duration: 60.0
burn_in: 2.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  # The lab's way (scenarios/README.md, "The worlds"): obstacles added one after another,
  # half of them set against one already standing, the others around the sensor.
  random: {count: 4, kinds: [table, pillar, panel], layout: lab, group: 0.5, surround: 1.0,
           min_gap: 0.5, keep_clear: 0.8}
sensor:
  model: mid360
  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}   # on a quadcopter resting at the room centre
  motion: {type: static}
actors:
  - {kind: human, height: 1.78, speed: 1.3, squeeze: {within: 1.5, speed: 0.2}, path: {type: roam}}
