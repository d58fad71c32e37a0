pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: margin-knots-range
robustness:
  margin_knots: {first: 1, last: 100}
