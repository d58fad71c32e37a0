pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: unknown-unit
object:
  shape: box
  mass: 140 grm
  length: 84 mm
  width: 20 mm
