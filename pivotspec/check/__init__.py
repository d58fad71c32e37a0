"""Independent verification of a `Plan` (docs/certificate.md).

Every lower-level LP of every uncertainty type is rebuilt from the plan's own angles, positions
and forces (each registered kind's ``rows``, built on ``mechanics``) and re-solved with CVXPY (OSQP,
Clarabel, HiGHS); the plan's constraints of eq. (13) are re-evaluated as residuals. Nothing the
MPEC computed is used as evidence: its own values are only compared against the re-solves.
"""

from .certificate import CERTIFICATE_FILE, certify_plan, write_certificate
from .inputs import PLAN_FILE, PlanInputError, load_plan, plan_problem
from .lp import SOLVER_OPTIONS, SOLVERS, LPSolution, solve_lp
from pivotspec.model import CERTIFICATE_FORMAT, Certificate, Check, LPRecord, LPSolve
from .tolerances import MARGIN_TOLERANCE, residual_tolerances

__all__ = [
    "CERTIFICATE_FILE", "CERTIFICATE_FORMAT", "Certificate", "Check", "LPRecord", "LPSolution", "LPSolve",
    "MARGIN_TOLERANCE", "PLAN_FILE", "PlanInputError", "SOLVERS", "SOLVER_OPTIONS", "certify_plan", "load_plan",
    "plan_problem", "residual_tolerances", "solve_lp", "write_certificate",
]
