# Moving platforms (issue 21; detector/README.md, "Moving platforms"): one room, flown six ways,
# every flight against the same room at rest at the same seed (the walkers keep off the square
# the flights stay in, so they walk the same paths in every job). The occupancy-grid detectors
# must keep their precision when the sensor hovers, flies and turns, with exact poses and with
# the poses a state estimator gives (sensor.odometry_noise model estimated). CI runs seed 1
# (scripts/test.sh: storm suite ... --seeds 1); the targets hold on seeds 1-3:
#   storm suite scenarios/suites/platform.yaml --jobs 2
# Measured 2026-12-24 (bash scripts/platform_table.sh), seeds 1-3, P@0.5 (R@0.5): storm-ng at
# rest 1.00 (0.77 / 0.71 / 0.70 per seed, 0.83 before issue 34's calibration: people slow down
# where the way is narrow, clusters of 20 points), every flight 0.99-1.00 with its recall within
# +0.05 / -0.044 of rest; dynablox 0.97-1.00; storm 0.99-1.00, recall within +0.03 / -0.036.
name: platform
detectors: [storm-ng, dynablox, storm]
seeds: [1, 2, 3]
jobs:
  - scenario: ../platform/rest.yaml
    criteria:
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.95}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.65}
      - {detector: dynablox, metric: precision, dist: 0.5, min: 0.95}
  - scenario: ../platform/hover.yaml
    criteria:
      - {detector: storm-ng, metric: precision, dist: 0.5, against: platform_rest, min: -0.02}
      - {detector: dynablox, metric: precision, dist: 0.5, against: platform_rest, min: -0.02}
      - {detector: storm, metric: precision, dist: 0.5, against: platform_rest, min: -0.02}
      - {detector: storm-ng, metric: recall, dist: 0.5, against: platform_rest, min: -0.05}
  - scenario: ../platform/slow.yaml
    criteria: &flight
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.95}
      - {detector: storm-ng, metric: recall, dist: 0.5, against: platform_rest, min: -0.05}
      - {detector: dynablox, metric: precision, dist: 0.5, min: 0.95}
      - {detector: dynablox, metric: recall, dist: 0.5, against: platform_rest, min: -0.05}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.95}
      - {detector: storm, metric: recall, dist: 0.5, against: platform_rest, min: -0.05}
  - scenario: ../platform/fast.yaml
    criteria: *flight
  - scenario: ../platform/spin.yaml
    criteria: *flight
  - scenario: ../platform/slow_est.yaml
    criteria: *flight
  - scenario: ../platform/fast_est.yaml
    criteria: *flight
