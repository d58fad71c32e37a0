# yaml-language-server: $schema=../../schema/pivotspec.schema.json
# Gear 1, mass and CoM error together (docs/joint-uncertainty.md): the largest box
# eps in [-k s, k s] x r in [-s, s] that every margin knot tolerates, k = |mg| / c_x = 0.0327 N/mm
# by default (equal fractions of the weight and of the CoM's lever arm). No lower level: the box's
# four vertices hold every contact condition exactly.
pivotspec: 1
extends: ../base/gear1.yaml
name: gear1-mass-com
description: gear1, joint mass + CoM box held at its vertices
robustness: {uncertainty: [mass, com]}
