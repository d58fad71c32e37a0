# yaml-language-server: $schema=../../schema/pivotspec.schema.json
# Settings shared by every shipped spec: Table I frictions and the paper's optimisation settings
# (model.md 5.2); every default not written here is model.md's (sections 2 and 6).
pivotspec: 1
contacts:
  wall: {mu: 0.3}    # mu_A
  floor: {mu: 0.3}   # mu_B
  finger: {mu: 0.8}  # mu_P
task:
  dt: 0.1 s
  start: {theta: 0 deg}   # p_y defaults to w_F/4 above the far face's bottom edge
  goal: {theta: 90 deg}
  cost: {Q: [0.1, 0.0], R: [0.01, 0.01]}
robustness:
  alpha: 0.001
  margin_knots: {first: 1}
solver: pivoting
