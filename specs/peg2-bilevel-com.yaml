# yaml-language-server: $schema=../schema/pivotspec.schema.json
pivotspec: 1
extends: base/peg2.yaml
name: peg2-bilevel-com
description: peg2, bilevel MPEC robust to CoM error, eq. (17) with (12)
robustness: {uncertainty: com}
