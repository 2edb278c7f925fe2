# GridNet's training data (storm dataset models/recipe.yaml --out data/gridnet): scenario x seed
# sequences per split. Training: the 21 worlds of scenarios/training/ (the lab's way of placing
# obstacles, issue 16; 0 .. 31 obstacles; 1-4 people at 0.5 .. 1.6 m/s, slowing where the way is
# narrow as in the paper's rooms (squeeze, issue 34); the sensor at rest, hovering, or flying squares
# at 0.5 .. 1 m/s), 4 seeds each: 84 sequences, 33,600 scans. Validation: two paper
# rooms (static sensor) and two moving-sensor worlds. Test: the paper's rooms with people and with the
# quadcopter (never seen in training: the paper's generalisation test) and two moving-sensor
# worlds. No seed is shared across splits, and none with the suites' seeds (1-3).
# The targets are the cells that hold a moving actor's returns in the scan (target: visible).
name: gridnet-v3
seconds: 40
target: visible
splits:
  train:
    - {scenario: ../scenarios/training/train_00_flight.yaml, seeds: [1001, 1002, 1003, 1004]}
    - {scenario: ../scenarios/training/train_00_hover.yaml, seeds: [1011, 1012, 1013, 1014]}
    - {scenario: ../scenarios/training/train_00_rest.yaml, seeds: [1021, 1022, 1023, 1024]}
    - {scenario: ../scenarios/training/train_04_flight.yaml, seeds: [1031, 1032, 1033, 1034]}
    - {scenario: ../scenarios/training/train_04_hover.yaml, seeds: [1041, 1042, 1043, 1044]}
    - {scenario: ../scenarios/training/train_04_rest.yaml, seeds: [1051, 1052, 1053, 1054]}
    - {scenario: ../scenarios/training/train_10_flight.yaml, seeds: [1061, 1062, 1063, 1064]}
    - {scenario: ../scenarios/training/train_10_hover.yaml, seeds: [1071, 1072, 1073, 1074]}
    - {scenario: ../scenarios/training/train_10_rest.yaml, seeds: [1081, 1082, 1083, 1084]}
    - {scenario: ../scenarios/training/train_16_flight.yaml, seeds: [1091, 1092, 1093, 1094]}
    - {scenario: ../scenarios/training/train_16_hover.yaml, seeds: [1101, 1102, 1103, 1104]}
    - {scenario: ../scenarios/training/train_16_rest.yaml, seeds: [1111, 1112, 1113, 1114]}
    - {scenario: ../scenarios/training/train_21_flight.yaml, seeds: [1121, 1122, 1123, 1124]}
    - {scenario: ../scenarios/training/train_21_hover.yaml, seeds: [1131, 1132, 1133, 1134]}
    - {scenario: ../scenarios/training/train_21_rest.yaml, seeds: [1141, 1142, 1143, 1144]}
    - {scenario: ../scenarios/training/train_26_flight.yaml, seeds: [1151, 1152, 1153, 1154]}
    - {scenario: ../scenarios/training/train_26_hover.yaml, seeds: [1161, 1162, 1163, 1164]}
    - {scenario: ../scenarios/training/train_26_rest.yaml, seeds: [1171, 1172, 1173, 1174]}
    - {scenario: ../scenarios/training/train_31_flight.yaml, seeds: [1181, 1182, 1183, 1184]}
    - {scenario: ../scenarios/training/train_31_hover.yaml, seeds: [1191, 1192, 1193, 1194]}
    - {scenario: ../scenarios/training/train_31_rest.yaml, seeds: [1201, 1205, 1203, 1204]}
  val:
    - {scenario: ../scenarios/paper/humans_16.yaml, seeds: [201]}
    - {scenario: ../scenarios/paper/humans_31.yaml, seeds: [202]}
    - {scenario: ../scenarios/training/train_21_flight.yaml, seeds: [203]}
    - {scenario: ../scenarios/training/train_10_hover.yaml, seeds: [204]}
  test:
    - {scenario: ../scenarios/paper/humans_04.yaml, seeds: [301]}
    - {scenario: ../scenarios/paper/humans_16.yaml, seeds: [302]}
    - {scenario: ../scenarios/paper/humans_21.yaml, seeds: [303]}
    - {scenario: ../scenarios/paper/humans_31.yaml, seeds: [304, 305]}
    - {scenario: ../scenarios/paper/quad_00.yaml, seeds: [306]}
    - {scenario: ../scenarios/paper/quad_11.yaml, seeds: [307, 308]}
    - {scenario: ../scenarios/paper/quad_26.yaml, seeds: [310, 311]}
    - {scenario: ../scenarios/training/train_26_flight.yaml, seeds: [312]}
    - {scenario: ../scenarios/training/train_16_hover.yaml, seeds: [313]}
