pivotspec: 1
extends: ../../../specs/base/peg1.yaml
name: unknown-solver
solver: nosuch
