pivotspec: 1
extends: ../../../specs/base/peg1.yaml
name: peg-tiny
object:
  rectangles:  # areas l w of 5e-326 m^2 round to 0, and the CoM divides by their sum
    - {length: 1.0e-5, width: 5.0e-321}
    - {length: 1.0e-5, width: 5.0e-321}
