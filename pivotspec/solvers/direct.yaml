# One IPOPT solve with the products a*b <= 0 (no relaxation). Degenerate MPECs violate every
# constraint qualification here; use it to compare against the homotopy, not as a default.
name: direct
description: auto backend, single direct solve with products <= 0
backend: auto
strategy: direct
ipopt:
  print_level: 0
  sb: "yes"
  max_iter: 3000
  constr_viol_tol: 1.0e-8
  compl_inf_tol: 1.0e-9
time_limit: 300
tolerances: {constraint_violation: 1.0e-7, complementarity: 1.0e-5, bound_violation: 1.0e-8}
