# yaml-language-server: $schema=../schema/pivotspec.schema.json
pivotspec: 1
extends: base/peg1.yaml
name: peg1-bilevel-mass
description: peg1, bilevel MPEC robust to mass error, eq. (17)
robustness: {uncertainty: mass}
