# Pivoting profile, the default of every spec (spec field `solver`): the engine's `default`
# profile plus two IPOPT options measured on the shipped pivoting specs (docs/solve-benchmark.md).
# They are not the engine's default because they send some MacMPEC problems (bard1, bard98,
# anandalingam_white90) to other local optima.
name: pivoting
description: default homotopy with adaptive barrier and exact bounds, for pivoting plans
backend: auto
prefer_ampl: false
strategy: homotopy
# the polish gets 500 IPOPT iterations: it starts from a solved point, and the shipped ones converge
# in 24-319; gear2-bilevel-com's wandered 1111 (20 s) to a point 8.6e-8 worse than its start.
# Only the benchmark stage polishes: the bilevel stage skips it (docs/mpec-engine.md).
# No stage_iter_limit: cutting intermediate stages changes the homotopy's path, and sent the
# execution-ready peg-1 mass plan to an optimum 29 % worse (docs/reformulations.md)
schedule: {eps_start: 1.0e-1, eps_factor: 1.0e-1, eps_end: 1.0e-10, polish: true, polish_iter_limit: 500}
ipopt:
  print_level: 0
  sb: "yes"
  max_iter: 3000
  constr_viol_tol: 1.0e-8
  compl_inf_tol: 1.0e-9
  # the adaptive barrier update needs ~10x fewer iterations along the homotopy than the monotone one
  mu_strategy: adaptive
  # keep bounds exact: a normal force of -6e-9 N would make its margin LP infeasible
  bound_relax_factor: 0
time_limit: 300
tolerances: {constraint_violation: 1.0e-7, complementarity: 1.0e-5, bound_violation: 1.0e-8}
warm_start: true
