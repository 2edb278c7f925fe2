name: three_crossing
description: >-
  Three people cross each other's paths in front of the sensor, occluding one another, and step
  aside to pass.
seed: 103
duration: 30.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  fixed:
    - {kind: pillar, at: [-2.5, -2.5]}
    - {kind: panel, at: [2.5, -2.5], yaw: 45}
    - {kind: table, at: [-3.0, 4.0]}
sensor:
  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}
actors:
  - {kind: human, speed: 1.3, path: {type: waypoints, points: [[-3.5, 2.0], [3.5, 2.0]], loop: true}}
  - {kind: human, speed: 1.1, height: 1.65, path: {type: waypoints, points: [[3.5, 2.4], [-3.5, 2.4]], loop: true}}
  - {kind: human, speed: 1.5, height: 1.85, path: {type: waypoints, points: [[1.0, 4.2], [1.0, -2.0]], loop: true}}
