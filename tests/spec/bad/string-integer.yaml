pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: string-integer
task:
  horizon: '60'
