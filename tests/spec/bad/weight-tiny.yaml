pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: weight-tiny
# m g = 1e-330 N rounds to 0
object: {mass: 1.0e-30}
gravity: -1.0e-300
