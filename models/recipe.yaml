# GridNet's training data (storm dataset models/recipe.yaml --out data/gridnet): scenario x seed
# sequences per split, in about the paper's proportions by scans (57 / 7 / 36 %: 16 / 2 / 10
# sequences of equal length). People only in training and validation; the test split adds the
# quadcopter, never seen in training (the paper's generalisation test). No seed is shared across
# splits, and none with the suites' seeds (1-3), so evaluation layouts are unseen.
name: gridnet-v1
seconds: 40
splits:
  train:
    - {scenario: ../scenarios/paper/humans_04.yaml, seeds: [101, 102, 103, 104]}
    - {scenario: ../scenarios/paper/humans_16.yaml, seeds: [111, 112, 113, 114]}
    - {scenario: ../scenarios/paper/humans_21.yaml, seeds: [121, 122, 123, 124]}
    - {scenario: ../scenarios/paper/humans_31.yaml, seeds: [131, 132, 133, 134]}
  val:
    - {scenario: ../scenarios/paper/humans_16.yaml, seeds: [201]}
    - {scenario: ../scenarios/paper/humans_31.yaml, seeds: [202]}
  test:
    - {scenario: ../scenarios/paper/humans_04.yaml, seeds: [301]}
    - {scenario: ../scenarios/paper/humans_16.yaml, seeds: [302]}
    - {scenario: ../scenarios/paper/humans_21.yaml, seeds: [303]}
    - {scenario: ../scenarios/paper/humans_31.yaml, seeds: [304, 305]}
    - {scenario: ../scenarios/paper/quad_00.yaml, seeds: [306]}
    - {scenario: ../scenarios/paper/quad_11.yaml, seeds: [307, 308]}
    - {scenario: ../scenarios/paper/quad_26.yaml, seeds: [310, 311]}
