# yaml-language-server: $schema=../schema/pivotspec.schema.json
pivotspec: 1
extends: base/peg2.yaml
name: peg2-bilevel-mass
description: peg2, bilevel MPEC robust to mass error, eq. (17)
robustness: {uncertainty: mass}
