# An experiment (issue 35): the training worlds with two fast floor movers each (a cart at 3 m/s,
# a small box at 5 m/s), no quadcopter; seeds no other split or suite uses. Measured, not shipped:
# models/README.md, "Fast movers that are not quadcopters".
name: gridnet-v3-fast
seconds: 40
target: visible
splits:
  train:
    - {scenario: ../scenarios/training/fast/train_00_flight_fast.yaml, seeds: [2001, 2002]}
    - {scenario: ../scenarios/training/fast/train_00_hover_fast.yaml, seeds: [2011, 2012]}
    - {scenario: ../scenarios/training/fast/train_00_rest_fast.yaml, seeds: [2021, 2022]}
    - {scenario: ../scenarios/training/fast/train_04_flight_fast.yaml, seeds: [2031, 2032]}
    - {scenario: ../scenarios/training/fast/train_04_hover_fast.yaml, seeds: [2041, 2042]}
    - {scenario: ../scenarios/training/fast/train_04_rest_fast.yaml, seeds: [2051, 2052]}
    - {scenario: ../scenarios/training/fast/train_10_flight_fast.yaml, seeds: [2061, 2062]}
    - {scenario: ../scenarios/training/fast/train_10_hover_fast.yaml, seeds: [2071, 2072]}
    - {scenario: ../scenarios/training/fast/train_10_rest_fast.yaml, seeds: [2081, 2082]}
    - {scenario: ../scenarios/training/fast/train_16_flight_fast.yaml, seeds: [2091, 2092]}
    - {scenario: ../scenarios/training/fast/train_16_hover_fast.yaml, seeds: [2101, 2102]}
    - {scenario: ../scenarios/training/fast/train_16_rest_fast.yaml, seeds: [2111, 2112]}
    - {scenario: ../scenarios/training/fast/train_21_flight_fast.yaml, seeds: [2121, 2122]}
    - {scenario: ../scenarios/training/fast/train_21_hover_fast.yaml, seeds: [2131, 2132]}
    - {scenario: ../scenarios/training/fast/train_21_rest_fast.yaml, seeds: [2141, 2142]}
    - {scenario: ../scenarios/training/fast/train_26_flight_fast.yaml, seeds: [2151, 2152]}
    - {scenario: ../scenarios/training/fast/train_26_hover_fast.yaml, seeds: [2161, 2162]}
    - {scenario: ../scenarios/training/fast/train_26_rest_fast.yaml, seeds: [2171, 2172]}
    - {scenario: ../scenarios/training/fast/train_31_flight_fast.yaml, seeds: [2181, 2182]}
    - {scenario: ../scenarios/training/fast/train_31_hover_fast.yaml, seeds: [2191, 2192]}
    - {scenario: ../scenarios/training/fast/train_31_rest_fast.yaml, seeds: [2201, 2202]}
