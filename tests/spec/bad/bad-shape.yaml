pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: bad-shape
object:
  shape: sphere
  mass: 140 g
