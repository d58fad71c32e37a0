pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: friction-out-of-range
contacts:
  wall: {mu: 3}
