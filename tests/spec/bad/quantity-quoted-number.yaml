pivotspec: 1
extends: ../../../specs/base/gear1.yaml
name: quantity-quoted-number
# a quoted number is text
object: {mass: '0.1'}
