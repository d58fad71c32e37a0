pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: bare-unit
object:
  mass: g
