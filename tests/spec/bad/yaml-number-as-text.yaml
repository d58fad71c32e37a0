pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: yaml-number-as-text
# YAML 1.1 reads a mantissa without a dot as text: 1e-1 is the string '1e-1'
contacts: {finger: {mu: 1e-1}}
