# yaml-language-server: $schema=../../schema/pivotspec.schema.json
# Gear 1 of Table I, side view = diametral section: l = diameter, w = thickness.
pivotspec: 1
extends: common.yaml
object:
  {shape: box, mass: 140 g, length: 84 mm, width: 20 mm, depth: 84 mm}
task: {horizon: 60}
