# yaml-language-server: $schema=../schema/pivotspec.schema.json
pivotspec: 1
extends: base/gear2.yaml
name: gear2-bilevel-com
description: gear2, bilevel MPEC robust to CoM error, eq. (17) with (12)
robustness: {uncertainty: com}
