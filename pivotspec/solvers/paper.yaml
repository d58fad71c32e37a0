# The paper's pipeline (model.md 2.5): the pivoting profile with the bilevel problem warm-started
# from the benchmark plan (13) instead of the quasi-static sweep. The same canonical plan as
# `pivoting` on every shipped spec (docs/selection.md), one stage more.
name: paper
description: pivoting profile, bilevel problem started from the benchmark plan (13), as the paper does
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
start: benchmark
time_limit: 300
tolerances: {constraint_violation: 1.0e-7, complementarity: 1.0e-5, bound_violation: 1.0e-8}
warm_start: true
