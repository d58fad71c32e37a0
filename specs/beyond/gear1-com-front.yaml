# yaml-language-server: $schema=../../schema/pivotspec.schema.json
# The gear-1 CoM trade-off front (docs/beyond.md): the weighted plan first, then r-* maximised with
# r+* held at F x its optimum, for four F. `pivotspec batch specs/beyond/gear1-com-front.yaml`.
pivotspec: 1
extends: ../base/gear1.yaml
name: gear1-com-front
description: gear1 CoM, lexicographic objective swept over the primary fraction F
robustness: {uncertainty: com, objective: lexicographic}
sweep:
  robustness.primary_fraction: [1.0, 0.9, 0.6, 0.3]
