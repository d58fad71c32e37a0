# yaml-language-server: $schema=../../schema/pivotspec.schema.json
# Peg 2 of Table I: (l2, w2) at the wall, (l1, w1) at the finger end, coaxial (model.md 5.1).
pivotspec: 1
extends: common.yaml
object:
  shape: peg
  mass: 85 g
  rectangles:
    - {length: 40 mm, width: 11 mm}
    - {length: 28 mm, width: 10 mm}
  align: coaxial
  com_weighting: area
  depth: 11 mm
task: {horizon: 15}
