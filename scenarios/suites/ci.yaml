# The CI regression suite (run by .ci/run): short scenarios plus two of the paper's, the four
# built detectors, two seeds, scored as the paper scores (harness/README.md). Thresholds sit a
# margin below what each detector measured here (storm suite scenarios/suites/ci.yaml,
# 2026-12-17, re-measured 2026-12-23 after issue 34's calibration: people slow down in narrow
# places, storm-ng and storm keep clusters of 20 points; the worst seed of two: one seed's room
# can hide far more than another's), so a
# regression fails and noise does not. The fidelity against the paper has its own suite
# (fidelity.yaml). Upper bounds pin the baselines' known failure modes (the paper's):
# LV-DOT's person-tuned filters never report a quadcopter; Dynablox's point-count filter loses
# the sparse quadcopter among obstacles. lvdot-nc is the original LV-DOT's code (detector/README.md,
# "LV-DOT"), held to what it measured here since (2026-12-23): box_crossing R 1.00 / 0.62 (at
# seed 2 the 1 m box at 1.5 m/s loses its track, as the original does on these scans),
# human_04_short R 1.00 / 0.99, humans_16 P 0.70 / 0.46. storm (with the shipped GridNet) is held to its own
# measured figures, not the paper's: here it does not beat storm-ng (models/README.md); its
# precision floors sit no more than 0.1 below storm-ng's measured precision.
name: ci
detectors: [storm, storm-ng, dynablox, lvdot-nc]
seeds: [1, 2]
jobs:
  - scenario: ../ci/box_crossing.yaml          # measured: every detector P 1.00 R 1.00 (lvdot-nc: above)
    criteria:
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.9}
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.95}
      - {detector: dynablox, metric: recall, dist: 0.5, min: 0.9}
      - {detector: lvdot-nc, metric: recall, dist: 0.5, min: 0.5}
      - {detector: storm, metric: recall, dist: 0.5, min: 0.9}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.95}
  - scenario: ../ci/human_04_short.yaml        # measured: every detector P 1.00 R 1.00, err 0.12-0.14
    criteria:
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.85}
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.95}
      - {detector: storm-ng, metric: pos_err, dist: 0.5, max: 0.25}
      - {detector: storm-ng, metric: ms_per_scan, max: 100}
      - {detector: dynablox, metric: recall, dist: 0.5, min: 0.85}
      - {detector: lvdot-nc, metric: recall, dist: 0.5, min: 0.8}
      - {detector: storm, metric: recall, dist: 0.5, min: 0.85}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.95}
      - {detector: storm, metric: ms_per_scan, max: 200}
  - scenario: ../ci/quad_11_short.yaml         # measured: storm-ng R 0.41/0.67 P 1.00/1.00, storm R 0.49/0.77
    criteria:
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.35}
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.9}
      - {detector: lvdot-nc, metric: recall, dist: 0.5, max: 0.05}
      - {detector: storm, metric: recall, dist: 0.5, min: 0.42}
  - scenario: ../paper/humans_16.yaml          # measured: storm-ng R 0.93/0.39 P 1.00/1.00, storm R 0.93/0.40, dynablox R 0.82/0.24, lvdot-nc P 0.70/0.46
    criteria:
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.34}
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.95}
      - {detector: dynablox, metric: recall, dist: 0.5, min: 0.2}
      - {detector: dynablox, metric: precision, dist: 0.5, min: 0.95}
      - {detector: lvdot-nc, metric: precision, dist: 0.5, min: 0.4}
      - {detector: storm, metric: recall, dist: 0.5, min: 0.35}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.9}
  - scenario: ../paper/quad_26.yaml            # measured: storm-ng R 0.42/0.33, storm R 0.45/0.34, dynablox R 0.40/0.32
    criteria:
      - {detector: storm, metric: recall, dist: 0.5, min: 0.29}
      - {detector: storm, metric: precision, dist: 0.5, min: 0.9}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.28}
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.9}
      - {detector: dynablox, metric: recall, dist: 0.5, max: 0.5}
      - {detector: lvdot-nc, metric: recall, dist: 0.5, max: 0.05}
