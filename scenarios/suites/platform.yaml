# Moving platforms (issue 21; detector/README.md, "Moving platforms"): one room, flown six ways,
# every flight against the same room at rest at the same seed (the walkers keep off the square
# the flights stay in, so they walk the same paths in every job). The occupancy-grid detectors
# must keep their precision when the sensor hovers, flies and turns, with exact poses and with
# the poses a state estimator gives (sensor.odometry_noise model estimated). CI runs seed 1
# (scripts/test.sh: storm suite ... --seeds 1); the targets hold on seeds 1-3:
#   storm suite scenarios/suites/platform.yaml --jobs 2
# Measured 2026-12-17, seeds 1-3, P@0.5 (R@0.5): storm-ng at rest 1.00 (0.83), hover 1.00,
# slow 0.985, fast 0.995, spin 1.00, slow/fast estimated 0.985/0.984, recall of every flight
# within +0.03 / -0.01 of rest; dynablox 0.98-1.00; storm 0.98-1.00.
name: platform
detectors: [storm-ng, dynablox, storm]
seeds: [1, 2, 3]
jobs:
  - scenario: ../platform/rest.yaml
    criteria:
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.95}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.7}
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
