# GridNet's place in STORM, in CI (scripts/test.sh): the full storm against storm-ng on the same
# scans, the paper's rows at the test seeds 1-3, 60 s each. The paper claims recall over STORM NG
# in clutter and on the never-seen quadcopter with precision unchanged. The shipped model
# (2026-12-24, issue 35: trained on the recalibrated worlds, fine-tuned with shifted grids, chosen
# on validation), fed the points from 0.1 m above the floor up (gridnet.z_min, 2026-12-25, chosen
# on validation), with storm's fusion rules (chosen on scenarios/suites/validation.yaml: any
# confirmed track recovered, explained within 0.45 m, blobs split at peaks 0.5 m apart; cells at
# 0.5 in blobs of two, checked on the unseen seeds 4-6) measured per seed 1 / 2 / 3
# (models/README.md, "In STORM: the paper's headline"):
#   people, 16 obstacles: +0.035 / +0.061 / +0.043 recall at 0.25 m, strict P@0.5 0 / -0.001 / -0.006
#   people, 31 obstacles: +0.142 / +0.067 / +0.083 at 0.25 m, +0.141 / +0.072 / +0.087 at 0.5 m,
#     strict P@0.5 -0.030 / -0.016 / -0.019
#   quadcopter, 0:  +0.390 / +0.385 / +0.311 at 0.5 m, +0.282 / +0.265 / +0.209 at 0.25 m
#   quadcopter, 11: +0.232 / +0.234 / +0.197 at 0.5 m, +0.180 / +0.173 / +0.149 at 0.25 m, P@0.5 0 / 0 / 0
#     (its pilot at 3.5 m/s since 2026-12-25, issue 34)
#   quadcopter, 26: +0.177 / +0.042 / +0.108 at 0.5 m, P@0.5 -0.012 / -0.009 / -0.003 (storm's 0.988 / 0.991 / 0.997)
# Every bound holds at every seed, about 0.01 below the lowest seed measured (one seed is one room),
# and storm's precision stays >= 0.97 (the lab's lowest STORM row). The same seed gives the same
# bytes. A model or a fusion that stops helping, or costs more precision, fails here. The paper's
# headline (+0.32 / +0.12 / +0.05 on the quadcopter) is reached on every row over the three seeds
# (+0.362 / +0.221 / +0.109); one seed among 26 obstacles gains +0.042.
name: gridnet
detectors: [storm, storm-ng]
seeds: [1, 2, 3]
jobs:
  - scenario: ../paper/humans_16.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.025}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.02, scoring: strict}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
  - scenario: ../paper/humans_31.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.055}
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.06}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.04, scoring: strict}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
  - scenario: ../paper/quad_00.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.30}
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.20}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
  - scenario: ../paper/quad_11.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.18}
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.13}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
  - scenario: ../paper/quad_26.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.03}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.02}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.97}
