pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: length-tiny
# the smallest double: half of it, the CoM's lever arm c_x, rounds to 0
object: {shape: box, mass: 0.1, length: 5.0e-324, width: 0.01}
