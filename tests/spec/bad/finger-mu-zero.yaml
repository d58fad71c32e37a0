pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: finger-mu-zero
contacts:
  finger: {mu: 0}
