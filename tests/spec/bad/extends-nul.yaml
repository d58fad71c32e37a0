pivotspec: 1
name: extends-nul
# a NUL byte no file name may hold
extends: "base\0.yaml"
