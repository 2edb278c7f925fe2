# GridNet's place in STORM, in CI (scripts/test.sh): the full storm against storm-ng on the same
# scans, the paper's rows at seed 1, 60 s. The paper claims recall over STORM NG in clutter with
# precision unchanged. The shipped model (2026-12-22: stride 3, free space) with storm's fusion
# rules (models/README.md: explained within 0.55 m, blobs split at peaks 0.5 m apart, chosen on the
# validation seeds) gives no recall loss anywhere. Since issue 34 (STORM NG keeps clusters of 20
# points, people slow in narrow places; the model not retrained) it gives, at this seed, +0.025
# at 0.25 m and +0.024 at 0.5 m among 31 obstacles (+0.031 / +0.050 before), and on the
# quadcopter among 11 obstacles +0.053 / +0.077 (nothing before: STORM NG left nothing to
# recover). Measured 2026-12-23; the same seed gives the same bytes. A model or a fusion that
# stops helping there, or costs more precision, fails here. The paper's headline gains (+0.32 /
# +0.12 / +0.05 on the quadcopter) are issue 35's.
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
  - scenario: ../paper/humans_31.yaml          # measured +0.025 recall at 0.25 m, +0.024 at 0.5 m
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.015}
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.015}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.02, scoring: strict}  # measured -0.014
  - scenario: ../paper/quad_11.yaml            # measured +0.053 recall at 0.25 m, +0.077 at 0.5 m
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.035}
      - {detector: storm, metric: recall, dist: 0.5, versus: storm-ng, min: 0.05}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01, scoring: strict}
