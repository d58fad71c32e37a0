pivotspec: 1
extends: ../../../specs/base/peg1.yaml
name: start-infeasible
task:
  start: {theta: 0 deg, p_y: 0 mm}
