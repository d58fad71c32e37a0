pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: start-force-limits
task:
  limits: {f_P_max: 0.5 N}
