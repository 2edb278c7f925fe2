# The paper's experiments (Tables I and II) rebuilt: every built detector, three seeds, 60 s each
# (storm sweep runs it; storm fidelity prints it beside the paper). The worlds are fitted to
# Dynablox's rows and LV-DOT NC's people rows, STORM NG's open parameters to its rows
# (scenarios/README.md, "Calibration against the lab"; detector/README.md, "STORM NG's open
# parameters"); storm (STORM NG + GridNet) and lvdot (LV-DOT with YOLO) are predicted. Criteria
# per job and seed: STORM NG a margin below the lowest seed measured (one seed is one room: among
# 16 obstacles its recall ranges 0.39 .. 0.93 over seeds 1-3); the full STORM never below STORM
# NG in clutter at 0.25 m with precision within 0.01 (0.03 among 26 obstacles, where a seed costs
# 0.019; measured on seeds 1-3 with the model of issue 35: +0.01 .. +0.13 among people, +0.02 ..
# +0.08 on the quadcopter at 0.25 m, +0.08 / +0.06 / +0.03 at 0.5 m among 0 / 11 / 26 obstacles,
# the lab's +0.32 / +0.12 / +0.05: models/README.md, "The shipped model"); lvdot's person boxes never lose
# recall against lvdot-nc, and, YOLO being closed-set, nothing on the quadcopter.
name: paper
detectors: [storm, storm-ng, dynablox, lvdot-nc, lvdot]
seeds: [1, 2, 3]
jobs:
  - scenario: ../paper/humans_04.yaml
    criteria:
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.85}
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.95}
  - scenario: ../paper/humans_16.yaml
    criteria:
      - {detector: lvdot, metric: recall, dist: 0.5, versus: lvdot-nc, min: 0.0}
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.0}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.35}
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.95}
  - scenario: ../paper/humans_21.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.0}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.28}
  - scenario: ../paper/humans_31.yaml
    criteria:
      - {detector: lvdot, metric: recall, dist: 0.5, versus: lvdot-nc, min: 0.0}
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.0}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.32}
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.95}
  - scenario: ../paper/quad_00.yaml
    criteria:
      - {detector: lvdot, metric: recall, dist: 0.5, max: 0.0}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.35}
  - scenario: ../paper/quad_11.yaml
    criteria:
      - {detector: lvdot, metric: recall, dist: 0.5, max: 0.0}
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.0}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.33}
  - scenario: ../paper/quad_26.yaml
    criteria:
      - {detector: lvdot, metric: recall, dist: 0.5, max: 0.0}
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.0}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.03}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.3}
