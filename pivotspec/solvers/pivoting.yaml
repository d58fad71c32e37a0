# Pivoting profile, the default of every spec (spec field `solver`): the engine's `default`
# profile plus two IPOPT options measured on the shipped pivoting specs (docs/solve-benchmark.md).
# They are not the engine's default because they send some MacMPEC problems (bard1, bard98,
# anandalingam_white90) to other local optima.
name: pivoting
description: default homotopy with adaptive barrier and exact bounds, for pivoting plans
backend: auto
prefer_ampl: false
strategy: homotopy
# No polish (products <= 0 after eps_end): whether it succeeds or is dropped flips with the last
# digit of the input (gear1-benchmark at a mass 1e-9 heavier: kept in one, dropped in the other,
# 25x the 1e-6 a plan may move, docs/selection.md); without it every benchmark plan is reproducible.
# No stage_iter_limit: cutting intermediate stages changes the homotopy's path, and sent the
# execution-ready peg-1 mass plan to an optimum 29 % worse (docs/reformulations.md)
schedule: {eps_start: 1.0e-1, eps_factor: 1.0e-1, eps_end: 1.0e-10, polish: false}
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
# the problem is solved from the quasi-static sweep, not from the benchmark plan (13): every path
# reaches the same canonical plan (docs/selection.md), and this one skips a stage. `paper` keeps
# the paper's two stages.
start: sweep
time_limit: 300
tolerances: {constraint_violation: 1.0e-7, complementarity: 1.0e-5, bound_violation: 1.0e-8}
warm_start: true
