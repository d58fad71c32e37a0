pivotspec: 1
extends: ../../../specs/base/gear1.yaml
robustness: {uncertainty: mass}
