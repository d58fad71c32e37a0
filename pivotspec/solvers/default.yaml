# Default MPEC profile: NL writer -> CasADi IPOPT in process (SX translator as fallback),
# warm-started Scholtes relaxation homotopy a*b <= eps, eps 1e-1 -> 1e-10.
name: default
description: auto backend, relaxation homotopy 1e-1 -> 1e-10 by x0.1
backend: auto
prefer_ampl: false
strategy: homotopy
schedule: {eps_start: 1.0e-1, eps_factor: 1.0e-1, eps_end: 1.0e-10, polish: true}
ipopt:
  print_level: 0
  sb: "yes"
  max_iter: 3000
  constr_viol_tol: 1.0e-8
  compl_inf_tol: 1.0e-9
time_limit: 300
tolerances: {constraint_violation: 1.0e-7, complementarity: 1.0e-5, bound_violation: 1.0e-8}
warm_start: true
