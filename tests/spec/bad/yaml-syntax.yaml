pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: yaml-syntax
object: {shape: box, mass: 140 g
task: {horizon: 60}
