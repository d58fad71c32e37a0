pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: negative-length
object: {shape: box, mass: 140 g,
  length: -84 mm, width: 20 mm}
