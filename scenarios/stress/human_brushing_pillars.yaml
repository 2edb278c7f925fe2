name: human_brushing_pillars
description: >-
  A person walks a loop that passes between foam pillars 0.8 m apart, brushing them within about
  0.2 m (the paper's proximity failure mode: nearest-neighbour checks merge the person with the pillar).
seed: 102
duration: 30.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  fixed:
    - {kind: pillar, at: [2.5, -0.72], height: 1.8}
    - {kind: pillar, at: [2.5, 0.72], height: 1.8}
    - {kind: pillar, at: [-0.72, 2.5], height: 1.4}
    - {kind: pillar, at: [0.72, 2.5], height: 1.4}
sensor:
  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}
actors:
  - kind: human
    speed: 1.3
    path: {type: waypoints, points: [[1.5, 0.0], [3.5, 0.0], [3.5, 3.5], [0.0, 3.5], [0.0, 1.5], [1.5, 1.5]], loop: true}
