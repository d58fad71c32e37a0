pivotspec: 1
extends: extends-cycle-a.yaml
name: cycle-b
