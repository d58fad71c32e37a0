pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: goal-unreachable
task:
  limits:
    omega_max: 0.1 deg/s
