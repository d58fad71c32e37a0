# yaml-language-server: $schema=../schema/pivotspec.schema.json
pivotspec: 1
extends: base/peg1.yaml
name: peg1-benchmark
description: peg1, benchmark contact-implicit TO, eq. (13)
robustness: {uncertainty: none}
