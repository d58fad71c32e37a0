pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: zero-mass
object:
  shape: box
  mass: 0 g
  length: 84 mm
  width: 20 mm
