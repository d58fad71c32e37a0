pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: goal-below-start
task:
  start: {theta: 60 deg}
  goal: {theta: 30 deg}
