# yaml-language-server: $schema=../schema/pivotspec.schema.json
pivotspec: 1
extends: base/gear2.yaml
name: gear2-bilevel-mass
description: gear2, bilevel MPEC robust to mass error, eq. (17)
robustness: {uncertainty: mass}
