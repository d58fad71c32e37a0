# yaml-language-server: $schema=../schema/pivotspec.schema.json
pivotspec: 1
extends: base/gear1.yaml
name: gear1-bilevel-mass
description: gear1, bilevel MPEC robust to mass error, eq. (17)
robustness: {uncertainty: mass}
