# yaml-language-server: $schema=../schema/pivotspec.schema.json
pivotspec: 1
extends: base/gear1.yaml
name: gear1-bilevel-com
description: gear1, bilevel MPEC robust to CoM error, eq. (17) with (12)
robustness: {uncertainty: com}
