# yaml-language-server: $schema=../../schema/pivotspec.schema.json
# Peg 1 of Table I: (l2, w2) at the wall, (l1, w1) at the finger end, coaxial (model.md 5.1).
pivotspec: 1
extends: common.yaml
object:
  shape: peg
  mass: 45 g
  rectangles:           # wall end first: the wider rectangle must be at the wall (model.md 1.4)
    - {length: 40 mm, width: 28 mm}
    - {length: 36 mm, width: 20 mm}
  align: coaxial
  com_weighting: area
  depth: 28 mm
task: {horizon: 15}
