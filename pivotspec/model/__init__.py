"""pivotspec.model: what every stage reads and writes, without Pyomo, CasADi or CVXPY.

`Problem` (a spec as plain SI numbers, the one place derived defaults are computed), the `Plan`
and `Certificate` file formats, reading a plan.json with clear input errors (`load_plan`,
`plan_task`, `plan_problem`), and the registry of uncertainty sets. It imports only `mechanics`,
`spec`, pydantic and numpy, so check, replay, report and batch read plans without the compiler.
"""

from .certificate import CERTIFICATE_FILE, CERTIFICATE_FORMAT, Certificate, Check, LPRecord, LPSolve, Verdict
from .inputs import MAX_PLAN_BYTES, PlanInputError, load_plan, plan_problem, plan_task, read_model, read_plan
from .plan import (
    KNOT_FIELDS,
    MARGIN_FIELDS,
    PLAN_FILE,
    PLAN_FORMAT,
    Intervals,
    Knots,
    Margins,
    Plan,
    Selection,
    StartOutcome,
    Worst,
    closed_form_margins,
    knots_from_arrays,
)
from .problem import Problem, problem_from_spec
from .state import MarginState, margin_state
from .uncertainty import MarginInfo, UncertaintySet, register, uncertainty_set, uncertainty_sets, unregister

__all__ = [
    "CERTIFICATE_FILE",
    "CERTIFICATE_FORMAT",
    "KNOT_FIELDS",
    "MARGIN_FIELDS",
    "MAX_PLAN_BYTES",
    "PLAN_FILE",
    "PLAN_FORMAT",
    "Certificate",
    "Check",
    "Intervals",
    "Knots",
    "LPRecord",
    "LPSolve",
    "MarginInfo",
    "MarginState",
    "Margins",
    "Plan",
    "PlanInputError",
    "Problem",
    "Selection",
    "StartOutcome",
    "UncertaintySet",
    "Verdict",
    "Worst",
    "closed_form_margins",
    "knots_from_arrays",
    "load_plan",
    "margin_state",
    "plan_problem",
    "plan_task",
    "problem_from_spec",
    "read_model",
    "read_plan",
    "register",
    "uncertainty_set",
    "uncertainty_sets",
    "unregister",
]
