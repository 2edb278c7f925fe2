# GridNet's place in STORM, in CI (scripts/test.sh): the full storm against storm-ng on the same
# scans, the paper's rows at seed 1, 60 s. The paper claims recall over STORM NG in clutter with
# precision unchanged. The shipped model (2026-12-22: stride 3, free space) with storm's fusion
# rules (models/README.md: explained within 0.55 m, blobs split at peaks 0.5 m apart, chosen on the
# validation seeds) gives no recall loss anywhere and, among 31 obstacles at this seed, +0.031 at
# 0.25 m and +0.050 at 0.5 m, for strict precision 0.014 lower (a second track on one person; the
# paper's precision is unchanged); the model before gave +0.043 / +0.057 / -0.015. Measured
# 2026-12-22; the same seed gives the same bytes. A model or a fusion that
# stops helping among 31 obstacles, or costs more precision, fails here. The paper's +0.05 at
# every clutter level is not reached, and even a perfect GridNet (storm-oracle) does not reach it
# at 16 and 21 obstacles (models/README.md, "What it does in STORM").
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
  - scenario: ../paper/humans_31.yaml          # measured +0.031 recall at 0.25 m, +0.050 at 0.5 m
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.03}
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.04}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.02, scoring: strict}  # measured -0.014
  - scenario: ../paper/quad_11.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.0}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01, scoring: strict}
