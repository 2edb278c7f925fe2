# STORM NG as this project recommends it for a real robot (`--detector-config
# detector/configs/storm-ng-sensitive.yaml`): the defaults before issue 34, which keep clusters of
# 3 dynamic points. Against the fitted defaults (clusters of 20, chosen so that storm-ng lands on
# the paper's STORM NG rows: detector/README.md, "STORM NG's open parameters") it finds the sparse
# fast quadcopter about twice as often (paper suite, seeds 1-3, recall at 0.5 m: 0.96 / 0.85 /
# 0.69 against 0.43 / 0.45 / 0.42 among 0 / 11 / 26 obstacles) at the same precision (1.00), and
# people as often or a little more (0.98 / 0.68 / 0.58 against 0.98 / 0.64 / 0.53 among 4 / 16 /
# 31). storm reads its own section: the same floor for STORM NG + GridNet, which adds +0.07 among
# 31 obstacles and +0.00 .. +0.01 on the quadcopter, which these clusters already find
# (models/README.md, "Against the sensitive STORM NG", issue 35).
storm-ng:
  cluster:
    min_points: 3
storm:
  cluster:
    min_points: 3
