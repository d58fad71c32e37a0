pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: unit-power-expression
object:
  mass: 2**3 g
