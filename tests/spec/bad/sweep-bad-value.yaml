pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: sweep-bad-value
sweep:
  object.mass: [140 g, -1 g]
