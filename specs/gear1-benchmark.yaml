# yaml-language-server: $schema=../schema/pivotspec.schema.json
pivotspec: 1
extends: base/gear1.yaml
name: gear1-benchmark
description: gear1, benchmark contact-implicit TO, eq. (13)
robustness: {uncertainty: none}
