pivotspec: 2
extends: ../../../specs/base/gear1.yaml
name: wrong-version
