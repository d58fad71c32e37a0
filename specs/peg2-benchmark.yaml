# yaml-language-server: $schema=../schema/pivotspec.schema.json
pivotspec: 1
extends: base/peg2.yaml
name: peg2-benchmark
description: peg2, benchmark contact-implicit TO, eq. (13)
robustness: {uncertainty: none}
