pivotspec: 1
name: extends-missing
extends: base/no-such-base.yaml
