# yaml-language-server: $schema=../../schema/pivotspec.schema.json
pivotspec: 1
extends: [../peg1-bilevel-mass.yaml, limits.yaml]
name: exec-peg1-bilevel-mass
description: peg1-bilevel-mass with the execution limits of limits.yaml (docs/execution.md)
# with 0.75 mu_P the paper's start p_y = w_F/4 has no static equilibrium (model.md 2.3): the
# finger starts at the middle of the face
task: {start: {p_y: 10 mm}}
