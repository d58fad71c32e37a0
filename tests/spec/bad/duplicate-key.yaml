pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: duplicate-key
object:
  shape: box
  mass: 140 g
  length: 84 mm
  mass: 150 g
  width: 20 mm
