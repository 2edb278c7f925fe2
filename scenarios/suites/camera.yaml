# LV-DOT's camera in CI (scripts/test.sh): the original LV-DOT's code (detector/README.md, "LV-DOT")
# with YOLO's person boxes (lvdot), with the depth image alone (lvdot-nc, the paper's LV-DOT NC)
# and with the LiDAR alone (lvdot-lidar, what the original's exec: reference ran), on the same
# scans: the paper's rows at seed 1, 60 s. Measured 2026-12-23 after issue 34's calibration
# (people slow down in narrow places): recall at 0.5 m of lvdot over lvdot-nc +0.059 among 16
# obstacles at this seed (0.292 against 0.233; seeds 1-3: +0.11, the lab's +0.08), precision 0.72
# (a person box on a table beside a person makes it human and force dynamic latches it); the
# depth branch leaves lvdot-nc's P and R equal to lvdot-lidar's here (at most 0.014 over the paper
# suite; the original's ROS node: 0.01); a closed-set detector never finds the quadcopter. The
# person boxes adding no recall, the
# depth branch moving LV-DOT far from its LiDAR path, or a person model that reports a quadcopter
# fails here.
name: camera
detectors: [lvdot, lvdot-nc, lvdot-lidar]
seeds: [1]
jobs:
  - scenario: ../paper/humans_16.yaml          # measured: lvdot P 0.723 R 0.292, lvdot-nc 0.702 / 0.233, lvdot-lidar 0.702 / 0.233
    criteria:
      - {detector: lvdot, metric: recall, dist: 0.5, versus: lvdot-nc, min: 0.0}
      - {detector: lvdot, metric: precision, dist: 0.5, min: 0.67}
      - {detector: lvdot-nc, metric: recall, dist: 0.5, versus: lvdot-lidar, min: -0.02, max: 0.02}
      - {detector: lvdot-nc, metric: precision, dist: 0.5, versus: lvdot-lidar, min: -0.02, max: 0.02}
  - scenario: ../paper/quad_11.yaml
    criteria:
      - {detector: lvdot, metric: recall, dist: 0.5, max: 0.0}
      - {detector: lvdot-nc, metric: recall, dist: 0.5, max: 0.0}
