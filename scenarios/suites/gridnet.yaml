# GridNet's place in STORM, in CI (scripts/test.sh): the full storm against storm-ng on the same
# scans, the paper's rows at the test seeds 1-3, 60 s each. The paper claims recall over STORM NG
# in clutter and on the never-seen quadcopter with precision unchanged. The shipped model
# (2026-12-24, issue 35: trained on the recalibrated worlds, fine-tuned with shifted grids, chosen
# on validation) with storm's fusion rules (chosen on scenarios/suites/validation.yaml: any
# confirmed track recovered, explained within 0.45 m, blobs split at peaks 0.5 m apart; cells at
# 0.5 in blobs of two, checked on the unseen seeds 4-6) measured per seed 1 / 2 / 3
# (models/README.md, "In STORM: the paper's headline"):
#   people, 16 obstacles: +0.032 / +0.031 / +0.043 recall at 0.25 m, strict P@0.5 -0.004 / +0.001 / -0.006
#   people, 31 obstacles: +0.137 / +0.053 / +0.083 at 0.25 m, +0.137 / +0.058 / +0.086 at 0.5 m,
#     strict P@0.5 -0.033 / -0.018 / -0.018
#   quadcopter, 0:  +0.107 / +0.203 / +0.128 at 0.5 m, +0.068 / +0.106 / +0.057 at 0.25 m
#   quadcopter, 11: +0.070 / +0.081 / +0.112 at 0.5 m, +0.047 / +0.032 / +0.063 at 0.25 m, P@0.5 0 / 0 / 0
#   quadcopter, 26: +0.061 / +0.025 / +0.079 at 0.5 m, P@0.5 -0.007 / -0.010 / 0 (storm's 0.993 / 0.990 / 1.000)
# Every bound holds at every seed, about 0.01 below the lowest seed measured (one seed is one room),
# and storm's precision stays >= 0.97 (the lab's lowest STORM row). The same seed gives the same
# bytes. A model or a fusion that stops helping, or costs more precision, fails here. The paper's
# headline (+0.32 / +0.12 / +0.05 on the quadcopter) is reached among 11 and 26 obstacles, not in
# the empty room: models/README.md says why.
name: gridnet
detectors: [storm, storm-ng]
seeds: [1, 2, 3]
jobs:
  - scenario: ../paper/humans_16.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.02}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.02, scoring: strict}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
  - scenario: ../paper/humans_31.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.04}
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.045}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.045, scoring: strict}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
  - scenario: ../paper/quad_00.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.095}
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.045}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
  - scenario: ../paper/quad_11.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.06}
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.02}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
  - scenario: ../paper/quad_26.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.015}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.02}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
