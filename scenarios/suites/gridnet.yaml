# GridNet's place in STORM, in CI (scripts/test.sh): the full storm against storm-ng on the same
# scans, the paper's rows at the test seeds 1-3, 60 s each. The paper claims recall over STORM NG
# in clutter and on the never-seen quadcopter with precision unchanged. The shipped model
# (2026-12-23, issue 35: trained on the recalibrated worlds) with storm's fusion rules (chosen on
# scenarios/suites/validation.yaml: any confirmed track recovered, explained within 0.45 m, blobs
# split at peaks 0.5 m apart; cells at 0.5 in blobs of two, since 2026-12-24, checked on the unseen
# seeds 4-6) measured per seed 1 / 2 / 3 (models/README.md, "The shipped model"):
#   people, 16 obstacles: +0.030 / +0.021 / +0.041 recall at 0.25 m, strict P@0.5 -0.003 / +0.001 / -0.002
#   people, 31 obstacles: +0.133 / +0.039 / +0.079 at 0.25 m, strict P@0.5 -0.034 / -0.019 / -0.016
#   quadcopter, 0:  +0.085 / +0.180 / +0.054 at 0.5 m, +0.050 / +0.106 / +0.017 at 0.25 m
#   quadcopter, 11: +0.060 / +0.082 / +0.095 at 0.5 m, +0.037 / +0.039 / +0.046 at 0.25 m, P@0.5 -0.017 / 0 / 0
#   quadcopter, 26: +0.053 / +0.023 / +0.061 at 0.5 m, P@0.5 -0.022 / -0.015 / 0 (storm's 0.978 / 0.985 / 1.000)
# Every bound holds at every seed, about 0.01 below the lowest seed measured (one seed is one room),
# and storm's precision stays >= 0.97 (the lab's lowest STORM row). The same seed gives the same
# bytes. A model or a fusion that stops helping, or costs more precision, fails here. The paper's
# headline (+0.32 / +0.12 / +0.05 on the quadcopter) is not reached: models/README.md says why.
name: gridnet
detectors: [storm, storm-ng]
seeds: [1, 2, 3]
jobs:
  - scenario: ../paper/humans_16.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.015}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.02, scoring: strict}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
  - scenario: ../paper/humans_31.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.03}
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.03}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.045, scoring: strict}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
  - scenario: ../paper/quad_00.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.045}
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
  - scenario: ../paper/quad_11.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.05}
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.03}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.025}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
  - scenario: ../paper/quad_26.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.015}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.03}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
