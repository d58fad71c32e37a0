pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: sweep-unknown-field
sweep:
  object.mass: [100 g, 140 g]
  object.colour: [red, blue]
