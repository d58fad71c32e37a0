pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: wrong-dimension
object:
  shape: box
  mass: 140 g
  length: 3 kg
  width: 20 mm
