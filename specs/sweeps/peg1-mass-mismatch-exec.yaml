# yaml-language-server: $schema=../../schema/pivotspec.schema.json
# The mass-mismatch sweep of peg1-mass-mismatch.yaml with the execution limits of
# specs/exec/limits.yaml (docs/execution.md). With 0.75 mu_P the paper's start p_y = w_F/4 has
# no static equilibrium: the finger starts in the middle of the finger-side face (w1 = 20 mm).
pivotspec: 1
extends: [../base/peg1.yaml, ../exec/limits.yaml]
name: peg1-mass-mismatch-exec
task: {start: {p_y: 10 mm}}
robustness: {uncertainty: mass}
sweep:
  object.mass: [32 g, 35 g, 45 g, 55 g]
  robustness.uncertainty: [none, mass]
