# yaml-language-server: $schema=../../schema/pivotspec.schema.json
# Gear 2 of Table I, side view = diametral section: l = diameter, w = thickness.
pivotspec: 1
extends: common.yaml
object:
  {shape: box, mass: 100 g, length: 121 mm, width: 9.5 mm, depth: 121 mm}
task: {horizon: 60}
