# yaml-language-server: $schema=../../schema/pivotspec.schema.json
# The mass-mismatch sweep (gear1-mass-mismatch.yaml) with the execution limits of
# specs/exec/limits.yaml (finger margin, edge distance, rates; docs/execution.md): 8 runs.
pivotspec: 1
extends: [../base/gear1.yaml, ../exec/limits.yaml]
name: gear1-mass-mismatch-exec
robustness: {uncertainty: mass}
# as in specs/exec: with 0.75 mu_P the finger starts at the middle of the face
task: {start: {p_y: 10 mm}}
sweep:
  object.mass: [100 g, 110 g, 140 g, 170 g]
  robustness.uncertainty: [none, mass]
