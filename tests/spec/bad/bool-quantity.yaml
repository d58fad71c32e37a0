pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: bool-quantity
object:
  shape: box
  mass: yes
  length: 84 mm
  width: 20 mm
