# yaml-language-server: $schema=../schema/pivotspec.schema.json
pivotspec: 1
extends: base/peg1.yaml
name: peg1-bilevel-com
description: peg1, bilevel MPEC robust to CoM error, eq. (17) with (12)
robustness: {uncertainty: com}
