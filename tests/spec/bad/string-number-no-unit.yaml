pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: string-number-no-unit
contacts:
  wall: {mu: '0.3'}
