pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: friction-mu-a-zero
contacts:
  wall: {mu: 0}
robustness: {uncertainty: friction}
