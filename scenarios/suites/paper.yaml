# The paper's experiments (Tables I and II) rebuilt: every built detector, three seeds, 60 s each
# (storm sweep runs it). Criteria hold STORM NG to a margin below the paper's STORM NG figures at
# DistThresh 0.5 m, and the full STORM (GridNet) to the paper's claim where it makes it: recall over
# STORM NG's in clutter with precision unchanged. Ours reaches no loss and +0.000 .. +0.021 at
# 0.25 m (seeds 1-3), not the paper's +0.05, which even a perfect GridNet (storm-oracle) misses at
# 16 and 21 obstacles (models/README.md), so the criteria ask for no loss;
# scenarios/suites/gridnet.yaml holds the measured gain in CI. LV-DOT (lvdot-nc, lvdot) is the
# original's code (detector/README.md, "LV-DOT"; the worlds were calibrated on Dynablox, not on it:
# its rows are a prediction): its person boxes never lose recall against lvdot-nc (measured +0.007
# / +0.000 / +0.034 among 16 obstacles, +0.000 / +0.000 / +0.075 among 31, seeds 1-3, where the
# paper's argument is a gain), and, YOLO being closed-set, nothing on the quadcopter.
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
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.6}
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.95}
  - scenario: ../paper/humans_21.yaml
    criteria:
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.0}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.5}
  - scenario: ../paper/humans_31.yaml
    criteria:
      - {detector: lvdot, metric: recall, dist: 0.5, versus: lvdot-nc, min: 0.0}
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.0}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.5}
      - {detector: storm-ng, metric: precision, dist: 0.5, min: 0.95}
  - scenario: ../paper/quad_00.yaml
    criteria:
      - {detector: lvdot, metric: recall, dist: 0.5, max: 0.0}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.7}
  - scenario: ../paper/quad_11.yaml
    criteria:
      - {detector: lvdot, metric: recall, dist: 0.5, max: 0.0}
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.0}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.45}
  - scenario: ../paper/quad_26.yaml
    criteria:
      - {detector: lvdot, metric: recall, dist: 0.5, max: 0.0}
      - {detector: storm, metric: recall, dist: 0.25, versus: storm-ng, min: 0.0}
      - {detector: storm, metric: precision, dist: 0.5, versus: storm-ng, min: -0.01}
      - {detector: storm-ng, metric: recall, dist: 0.5, min: 0.4}
