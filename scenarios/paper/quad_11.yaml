name: quad_11
description: >-
  A quadcopter flies among 11 obstacles, up to 3.5 m/s (Table II, 11 obstacles).
seed: 11
duration: 60.0
burn_in: 2.0
room:
  size: [10.0, 10.0, 3.0]
obstacles:
  # The lab's way (scenarios/README.md, "The worlds"): obstacles added one after another,
  # half of them set against one already standing, the others around the sensor.
  random: {count: 11, kinds: [table, pillar, panel], layout: lab, group: 0.5, surround: 1.0,
           min_gap: 0.5, keep_clear: 1.0}   # 1 m: room for the flying quadcopter to pass the sensor's
sensor:
  model: mid360
  mount: {at: [0.0, 0.0, 0.5], rpy: [0, 0, 0]}   # on a quadcopter resting at the room centre
  motion: {type: static}
actors:
  - kind: quadcopter
    # Among obstacles a pilot flies slower ("fast flight speeds, that are easily achieved in
    # uncluttered spaces", paper Sec. IV-D), the more so the fuller the room: 5 m/s in the empty
    # room (Fig. 5), 3 among 26 obstacles, 3.5 among 11. The paper gives no speed here: 3.5 is
    # fitted (3.5 .. 4.0 land Dynablox and STORM NG on their rows; scenarios/README.md).
    max_speed: 3.5
    max_accel: 8.0
    altitude: [1.0, 2.2]   # a pilot's band: above the tables, below the ceiling's 0.8 m
    wall_margin: 0.2
    path: {type: roam}
