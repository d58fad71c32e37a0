pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: mass-huge
object:
  mass: 1e20 kg
