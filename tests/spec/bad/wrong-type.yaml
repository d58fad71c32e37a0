pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: wrong-type
task:
  horizon: sixty
