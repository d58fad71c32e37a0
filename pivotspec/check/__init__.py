"""Independent verification of a `Plan` (docs/certificate.md).

Every lower-level LP of every uncertainty type is rebuilt from the plan's own angles, positions
and forces (each registered kind's ``rows``, built on ``mechanics``) and re-solved with CVXPY (OSQP,
Clarabel, HiGHS); the plan's constraints of eq. (13) are re-evaluated as residuals. Nothing the
MPEC computed is used as evidence: its own values are only compared against the re-solves.
"""

from pivotspec.model import (
    CERTIFICATE_FILE,
    CERTIFICATE_FORMAT,
    PLAN_FILE,
    Certificate,
    Check,
    LPRecord,
    LPSolve,
    PlanInputError,
    load_plan,
    plan_problem,
)

from .certificate import certify_plan, write_certificate
from .lp import SOLVER_OPTIONS, SOLVERS, solve_lp
from .tolerances import margin_tolerance, residual_tolerances

__all__ = [
    "CERTIFICATE_FILE",
    "CERTIFICATE_FORMAT",
    "PLAN_FILE",
    "SOLVERS",
    "SOLVER_OPTIONS",
    "Certificate",
    "Check",
    "LPRecord",
    "LPSolve",
    "PlanInputError",
    "certify_plan",
    "load_plan",
    "margin_tolerance",
    "plan_problem",
    "residual_tolerances",
    "solve_lp",
    "write_certificate",
]
