# Where storm's fusion settings are chosen (issue 35): the paper's four people rooms at the
# validation seeds 201-203, which neither the suites (1-3) nor GridNet's training (1001-1205) or
# test split (301-313) use; GridNet's own val split holds humans_16 at 201 and humans_31 at 202.
# No quadcopter: it is the paper's generalisation test, never seen by the network nor by the
# choice of the rules that fuse it. `--detector storm-oracle` (a perfect GridNet) gives a rule's ceiling.
# No criteria: it is a measuring bench (`storm sweep scenarios/suites/validation.yaml --jobs 2
# --detector-config F`), not a gate.
name: validation
detectors: [storm, storm-ng]
seeds: [201, 202, 203]
jobs:
  - scenario: ../paper/humans_04.yaml
  - scenario: ../paper/humans_16.yaml
  - scenario: ../paper/humans_21.yaml
  - scenario: ../paper/humans_31.yaml
