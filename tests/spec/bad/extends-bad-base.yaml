pivotspec: 1
extends: bad-base.base.yaml
name: extends-bad-base
