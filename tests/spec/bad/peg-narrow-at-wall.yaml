pivotspec: 1
extends: ../../../specs/base/peg1.yaml
name: peg-narrow-at-wall
object:
  shape: peg
  mass: 45 g
  rectangles:
    - {length: 36 mm, width: 20 mm}
    - {length: 40 mm, width: 28 mm}
