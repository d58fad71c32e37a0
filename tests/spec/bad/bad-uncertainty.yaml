pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: bad-uncertainty
robustness:
  uncertainty: weight
