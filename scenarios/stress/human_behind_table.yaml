name: human_behind_table
description: >-
  A person walks back and forth behind a collapsible table, so that from the sensor only the upper
  body shows above the 0.74 m top (the paper's occlusion failure mode).
seed: 101
duration: 30.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  fixed:
    - {kind: table, at: [2.0, 0.0], yaw: 90}
    - {kind: table, at: [2.0, 2.1], yaw: 90}
sensor:
  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}
actors:
  - kind: human
    height: 1.75
    speed: 1.0
    path: {type: waypoints, points: [[2.85, -1.2], [2.85, 3.2]], loop: true}
