pivotspec: 1
extends: extends-cycle-b.yaml
name: cycle-a
