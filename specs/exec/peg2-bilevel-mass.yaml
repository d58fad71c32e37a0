# yaml-language-server: $schema=../../schema/pivotspec.schema.json
# A calibration plan of the replay controller (benchmarks/calibrate_replay.py): the study does not
# replay peg2, so the controller's constants are picked apart from the plans it judges (docs/replay.md).
pivotspec: 1
extends: [../peg2-bilevel-mass.yaml, limits.yaml]
name: exec-peg2-bilevel-mass
description: peg2-bilevel-mass with the execution limits of limits.yaml (docs/execution.md)
# the paper's start p_y = w_F/4 lies within 3 mm of an edge: the finger starts at the middle of the face
task: {start: {p_y: 5 mm}}
