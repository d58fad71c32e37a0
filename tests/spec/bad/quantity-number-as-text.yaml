pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: quantity-number-as-text
# YAML 1.1 reads a mantissa without a dot as text, in a quantity field as in any other
object: {mass: 1e-1}
