pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: unit-sum-expression
object:
  mass: 140 g + 10 g
