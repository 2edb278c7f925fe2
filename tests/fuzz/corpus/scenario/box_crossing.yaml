name: box_crossing
description: "A 0.5 x 0.5 x 1.0 m box crosses the empty room at 1.5 m/s, the simplest regression case."
seed: 201
duration: 10.0
room:
  size: [10.0, 10.0, 3.0]
sensor:
  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}
actors:
  - {kind: box, size: [0.5, 0.5, 1.0], speed: 1.5, path: {type: waypoints, points: [[-3.5, 2.5], [3.5, 2.5]], loop: true}}
