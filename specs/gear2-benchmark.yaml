# yaml-language-server: $schema=../schema/pivotspec.schema.json
pivotspec: 1
extends: base/gear2.yaml
name: gear2-benchmark
description: gear2, benchmark contact-implicit TO, eq. (13)
robustness: {uncertainty: none}
