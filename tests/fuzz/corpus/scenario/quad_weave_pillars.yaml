name: quad_weave_pillars
description: >-
  A quadcopter slaloms around a row of three 2.2 m foam pillars at 1.2 m altitude, close to and
  behind them.
seed: 105
duration: 30.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  fixed:
    - {kind: pillar, at: [-2.8, 3.0], height: 2.2}
    - {kind: pillar, at: [0.0, 3.0], height: 2.2}
    - {kind: pillar, at: [2.8, 3.0], height: 2.2}
sensor:
  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}
actors:
  - kind: quadcopter
    max_speed: 3.0
    max_accel: 6.0
    altitude: [1.0, 1.5]
    path:
      type: waypoints
      loop: true
      points: [[-4.2, 3.0, 1.2], [-2.8, 4.4, 1.2], [-1.4, 3.0, 1.3], [0.0, 1.6, 1.2], [1.4, 3.0, 1.2],
               [2.8, 4.4, 1.3], [4.2, 3.0, 1.2], [3.0, 0.9, 1.2], [-3.0, 0.9, 1.3]]
