# yaml-language-server: $schema=../../schema/pivotspec.schema.json
# The mass-mismatch sweep of gear1-mass-mismatch.yaml with the execution limits of
# specs/exec/limits.yaml (docs/execution.md): the plans the replay study executes beside the
# paper's. With 0.75 mu_P the paper's start p_y = w/4 has no static equilibrium: the finger starts
# in the middle of the face.
pivotspec: 1
extends: [../base/gear1.yaml, ../exec/limits.yaml]
name: gear1-mass-mismatch-exec
task: {start: {p_y: 10 mm}}
robustness: {uncertainty: mass}
sweep:
  object.mass: [100 g, 110 g, 140 g, 170 g]
  robustness.uncertainty: [none, mass]
