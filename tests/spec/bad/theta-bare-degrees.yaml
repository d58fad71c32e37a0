pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: theta-bare-degrees
task:
  goal: {theta: 90}
