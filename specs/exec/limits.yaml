# yaml-language-server: $schema=../../schema/pivotspec.schema.json
# Execution limits (docs/execution.md): what makes a plan executable by a real fingertip, on top of
# the paper's problem. The specs of this folder extend a shipped spec and this file.
pivotspec: 1
task:
  execution:
    finger_margin: 0.25      # m_P: plan the finger with 0.75 mu_P (E1)
    edge_distance: 3 mm      # d: the replay controller keeps its contact target 3 mm inside the edges (E2)
    slide_rate_max: 20 mm/s  # the finger slides at most 2 mm per 0.1 s knot (E3)
    force_rate_max: 10 N/s   # a finger force component changes at most 1 N per knot (E4)
    omega_rate_max: 2 rad/s^2  # no jump of the rotation rate onto the goal (E5)
