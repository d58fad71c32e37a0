# Default homotopy, but the NLP is built by the direct Pyomo -> CasADi SX translator
# (no NL file): for models the NL import rejects, and to cross-check the NL route.
name: translator
description: SX translator backend, relaxation homotopy 1e-1 -> 1e-10 by x0.1
backend: translator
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
