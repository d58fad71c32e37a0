# MPC profile (docs/mpc.md): the pivoting profile for warm re-solves of a Planner. A re-plan starts
# at the final relaxation from the last plan's point and multipliers; IPOPT's default barrier
# (mu_init 0.1, bound pushes 1e-2) would first push that point back into the interior and throw the
# warm start away, so the barrier starts small and the pushes are tiny (the probe of issue 27).
name: mpc
description: pivoting profile with IPOPT warm-start options, for the MPC's re-plans
backend: auto
prefer_ampl: false
strategy: homotopy
schedule: {eps_start: 1.0e-1, eps_factor: 1.0e-1, eps_end: 1.0e-10, polish: false}
ipopt:
  print_level: 0
  sb: "yes"
  max_iter: 3000
  constr_viol_tol: 1.0e-8
  compl_inf_tol: 1.0e-9
  bound_relax_factor: 0
  mu_strategy: monotone
  mu_init: 1.0e-6
  warm_start_bound_push: 1.0e-9
  warm_start_slack_bound_push: 1.0e-9
  warm_start_mult_bound_push: 1.0e-9
start: sweep
time_limit: 300
tolerances: {constraint_violation: 1.0e-7, complementarity: 1.0e-5, bound_violation: 1.0e-8}
warm_start: true
