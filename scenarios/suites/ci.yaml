# The CI regression suite: short scenarios, every detector, two seeds. Thresholds are the paper's
# figures with a margin (Tables I and II); they become binding once the detectors land.
name: ci
detectors: [storm, storm-ng, dynablox, lvdot-nc]
seeds: [1, 2]
jobs:
  - scenario: ../ci/box_crossing.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.5, min: 0.9}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.95}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.9}
  - scenario: ../ci/human_04_short.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.5, min: 0.85}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.95}
      - {detector: storm, metric: pos_err, dist: 0.5, max: 0.25}
      - {detector: storm, metric: ms_per_scan, max: 100}
  - scenario: ../ci/quad_11_short.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.5, min: 0.4}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.9}
