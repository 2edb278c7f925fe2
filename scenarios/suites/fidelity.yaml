# Fidelity against the paper's lab, on a short run (scripts/test.sh): dynablox, which gives the
# original Dynablox's detections on the same scans (detector/README.md), on the paper's rows at
# seed 1. The bands sit 0.05 around what it measured (2026-12-17; the same seed gives the same
# bytes), so a change of the worlds or of dynablox that moves a row fails here; the paper's own
# value of each row is in its comment. The full check, three seeds against the paper's values
# and the calibration's bounds, is `storm fidelity` (scenarios/README.md, "Calibration against
# the lab"); ours against the original's recorded detections is a unit test (storm fidelity
# --reference).
name: fidelity
detectors: [dynablox]
seeds: [1]
jobs:
  - scenario: ../paper/humans_04.yaml          # measured 0.962; paper 0.91
    criteria:
      - {detector: dynablox, metric: recall, dist: 0.5, min: 0.91, max: 1.0}
      - {detector: dynablox, metric: precision, dist: 0.5, min: 0.95}
  - scenario: ../paper/humans_16.yaml          # measured 0.772; paper 0.60
    criteria:
      - {detector: dynablox, metric: recall, dist: 0.5, min: 0.72, max: 0.82}
      - {detector: dynablox, metric: precision, dist: 0.5, min: 0.95}
  - scenario: ../paper/humans_31.yaml          # measured 0.749; paper 0.48
    criteria:
      - {detector: dynablox, metric: recall, dist: 0.5, min: 0.70, max: 0.80}
      - {detector: dynablox, metric: precision, dist: 0.5, min: 0.95}
  - scenario: ../paper/quad_00.yaml            # measured 0.506; paper 0.42
    criteria:
      - {detector: dynablox, metric: recall, dist: 0.5, min: 0.46, max: 0.56}
      - {detector: dynablox, metric: precision, dist: 0.5, min: 0.95}
  - scenario: ../paper/quad_11.yaml            # measured 0.576; paper 0.50
    criteria:
      - {detector: dynablox, metric: recall, dist: 0.5, min: 0.53, max: 0.63}
      - {detector: dynablox, metric: precision, dist: 0.5, min: 0.95}
  - scenario: ../paper/quad_26.yaml            # measured 0.420; paper 0.41
    criteria:
      - {detector: dynablox, metric: recall, dist: 0.5, min: 0.37, max: 0.47}
      - {detector: dynablox, metric: precision, dist: 0.5, min: 0.95}
