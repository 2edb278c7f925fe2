# Fidelity against the paper's lab, on the paper's rows at seed 1 (scripts/test.sh): the three
# fitted methods, each in bands 0.05 around what it measured here (2026-12-23, quad_11 2026-12-25; the same seed gives
# the same bytes), so that a change of the worlds or of a detector that moves a row fails. Fitted
# (scenarios/README.md, "Calibration against the lab"; detector/README.md, "STORM NG's open
# parameters"): the worlds to dynablox (which gives the original Dynablox's detections) and to
# lvdot-nc's people rows (the original LV-DOT's code), storm-ng's open parameters to its rows.
# One seed is one room, so these are the seed's values, not the paper's (in each comment: ours at
# seed 1 / the paper's); the three-seed check against the paper's values and the bounds is
# `storm fidelity`. Ours against the originals' recorded detections is a unit test (storm
# fidelity --reference).
name: fidelity
detectors: [dynablox, lvdot-nc, storm-ng]
seeds: [1]
jobs:
  - scenario: ../paper/humans_04.yaml          # dynablox 0.978 / 0.91, lvdot-nc 0.724 / 0.75 (P 0.695 / 0.96), storm-ng 0.990 / 0.91
    criteria:
      - {detector: dynablox, metric: recall, dist: 0.5, min: 0.93, max: 1.0}
      - {detector: dynablox, metric: precision, dist: 0.5, min: 0.95}
      - {detector: lvdot-nc, metric: recall, dist: 0.5, min: 0.67, max: 0.77}
      - {detector: lvdot-nc, metric: precision, dist: 0.5, min: 0.64, max: 0.75}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.94, max: 1.0}
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.98}
  - scenario: ../paper/humans_16.yaml          # dynablox 0.823 / 0.60, lvdot-nc 0.233 / 0.05 (P 0.702 / 0.95), storm-ng 0.927 / 0.65
    criteria:
      - {detector: dynablox, metric: recall, dist: 0.5, min: 0.77, max: 0.87}
      - {detector: dynablox, metric: precision, dist: 0.5, min: 0.95}
      - {detector: lvdot-nc, metric: recall, dist: 0.5, min: 0.18, max: 0.28}
      - {detector: lvdot-nc, metric: precision, dist: 0.5, min: 0.65, max: 0.75}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.88, max: 0.98}
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.98}
  - scenario: ../paper/humans_31.yaml          # dynablox 0.746 / 0.48, lvdot-nc 0.017 / 0.05 (P 0.674 / 0.77), storm-ng 0.625 / 0.55
    criteria:
      - {detector: dynablox, metric: recall, dist: 0.5, min: 0.70, max: 0.80}
      - {detector: dynablox, metric: precision, dist: 0.5, min: 0.95}
      - {detector: lvdot-nc, metric: recall, dist: 0.5, min: 0.0, max: 0.07}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.57, max: 0.68}
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.98}
  - scenario: ../paper/quad_00.yaml            # dynablox 0.497 / 0.42, storm-ng 0.463 / 0.49
    criteria:
      - {detector: dynablox, metric: recall, dist: 0.5, min: 0.45, max: 0.55}
      - {detector: dynablox, metric: precision, dist: 0.5, min: 0.95}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.41, max: 0.51}
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.98}
      - {detector: lvdot-nc, metric: recall, dist: 0.5, max: 0.0}
  - scenario: ../paper/quad_11.yaml            # dynablox 0.493 / 0.50, storm-ng 0.481 / 0.40
    criteria:
      - {detector: dynablox, metric: recall, dist: 0.5, min: 0.44, max: 0.54}
      - {detector: dynablox, metric: precision, dist: 0.5, min: 0.95}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.43, max: 0.53}
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.98}
  - scenario: ../paper/quad_26.yaml            # dynablox 0.401 / 0.41, storm-ng 0.419 / 0.40
    criteria:
      - {detector: dynablox, metric: recall, dist: 0.5, min: 0.35, max: 0.45}
      - {detector: dynablox, metric: precision, dist: 0.5, min: 0.95}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.37, max: 0.47}
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.98}
