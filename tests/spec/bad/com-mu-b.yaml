pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: com-mu-b
contacts:
  floor: {mu: 1.2}
robustness: {uncertainty: com}
