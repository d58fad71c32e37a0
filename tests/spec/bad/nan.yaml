pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: nan
object:
  shape: box
  mass: .nan
  length: 84 mm
  width: 20 mm
