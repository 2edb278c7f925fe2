# GridNet's place in STORM, in CI (scripts/test.sh): the full storm against storm-ng on the same
# scans, the paper's rows at seed 1, 60 s. The paper claims recall over STORM NG in clutter with
# precision unchanged; the shipped model (models/README.md) gives no recall loss anywhere, +0.007
# at 0.25 m among 31 obstacles (measured 2026-12-18 at seed 1; the same seed gives the same
# bytes), and precision within 0.01 under both scorings. A model that stops helping among 31
# obstacles, or costs precision anywhere, fails here. The paper's +0.05 is not reached
# (models/README.md, "What it does in STORM").
name: gridnet
detectors: [storm, storm-ng]
seeds: [1]
jobs:
  - scenario: ../paper/humans_04.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.0}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01, scoring: strict}
  - scenario: ../paper/humans_16.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.0}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01, scoring: strict}
  - scenario: ../paper/humans_31.yaml          # measured +0.007 recall at 0.25 m, +0.011 at 0.5 m
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.004}
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.006}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01, scoring: strict}
  - scenario: ../paper/quad_11.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.0}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01, scoring: strict}
