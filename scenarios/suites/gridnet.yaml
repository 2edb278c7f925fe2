# GridNet's place in STORM, in CI (scripts/test.sh): the full storm against storm-ng on the same
# scans, the paper's rows at the test seeds 1-3, 60 s each. The paper claims recall over STORM NG
# in clutter and on the never-seen quadcopter with precision unchanged. The shipped model
# (2026-12-23, issue 35: trained on the recalibrated worlds) with storm's fusion rules (chosen on
# scenarios/suites/validation.yaml: any confirmed track recovered, explained within 0.45 m, blobs
# split at peaks 0.5 m apart) measured per seed 1 / 2 / 3 (models/README.md, "The shipped model"):
#   people, 16 obstacles: +0.025 / +0.012 / +0.035 recall at 0.25 m, strict P@0.5 -0.006 / 0 / -0.002
#   people, 31 obstacles: +0.130 / +0.029 / +0.073 at 0.25 m, strict P@0.5 -0.032 / -0.003 / -0.012
#   quadcopter, 0:  +0.071 / +0.128 / +0.047 at 0.5 m, +0.049 / +0.081 / +0.016 at 0.25 m
#   quadcopter, 11: +0.049 / +0.067 / +0.062 at 0.5 m, P@0.5 -0.008 / 0 / 0
#   quadcopter, 26: +0.030 / +0.019 / +0.052 at 0.5 m, P@0.5 -0.019 / -0.010 / 0
# Every bound holds at every seed, a margin below the lowest seed measured (one seed is one room),
# and storm's precision stays >= 0.97 (the lab's lowest STORM row). The same seed gives the same
# bytes. A model or a fusion that stops helping, or costs more precision, fails here. The paper's
# headline (+0.32 / +0.12 / +0.05 on the quadcopter) is not reached: models/README.md says why.
name: gridnet
detectors: [storm, storm-ng]
seeds: [1, 2, 3]
jobs:
  - scenario: ../paper/humans_16.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.005}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.02, scoring: strict}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
  - scenario: ../paper/humans_31.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.02}
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.02}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.045, scoring: strict}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
  - scenario: ../paper/quad_00.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.035}
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.008}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
  - scenario: ../paper/quad_11.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.035}
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.025}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.02}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
  - scenario: ../paper/quad_26.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.03}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
