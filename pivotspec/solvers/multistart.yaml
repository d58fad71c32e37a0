# The pivoting profile with multi-start (pivotspec.pipeline.multistart, docs/multistart.md): the
# benchmark start of the `paper` profile, then quasi-static sweeps with the finger at the middle
# or the upper quarter of its face and the four angle schedules; the best certified plan is kept
# and every start's outcome is recorded in plan.json (`starts`).
name: multistart
description: pivoting profile, best of 8 deterministic starts (benchmark plan and quasi-static sweeps)
backend: auto
prefer_ampl: false
strategy: homotopy
# the schedule of pivoting.yaml, whose comment says why no polish and no stage limit
schedule: {eps_start: 1.0e-1, eps_factor: 1.0e-1, eps_end: 1.0e-10, polish: false}
ipopt:
  print_level: 0
  sb: "yes"
  max_iter: 3000
  constr_viol_tol: 1.0e-8
  compl_inf_tol: 1.0e-9
  mu_strategy: adaptive
  bound_relax_factor: 0
time_limit: 300
tolerances: {constraint_violation: 1.0e-7, complementarity: 1.0e-5, bound_violation: 1.0e-8}
warm_start: true
starts:
  - benchmark                       # what the `paper` profile does
  - sweep                           # the quasi-static sweep itself, finger kept at the start (`pivoting`)
  - {p_y: 0.5}                      # finger moved to the middle of its face
  - {p_y: 0.75}                     # ... to the upper quarter
  - {schedule: smooth}              # slow start and end
  - {schedule: early}               # fast start
  - {schedule: late}                # fast end
  - {p_y: 0.75, schedule: smooth}
