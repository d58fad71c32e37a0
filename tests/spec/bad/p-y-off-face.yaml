pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: p-y-off-face
task:
  start:
    p_y: 50 mm
