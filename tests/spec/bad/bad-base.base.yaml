pivotspec: 1
extends: ../../../specs/base/gear1.yaml
object: {shape: box, mass: 140 g, length: 84 mm, width: 20 mm, depth: -1 mm}
