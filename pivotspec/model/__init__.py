"""pivotspec.model: what every stage reads and writes, without Pyomo, CasADi or CVXPY.

`Problem` (a spec as plain SI numbers, the one place derived defaults are computed), the `Plan`
and `Certificate` file formats, reading a plan.json with clear input errors (`load_plan`,
`plan_task`, `plan_problem`), and the registry of uncertainty sets (which lives in
`pivotspec.spec.uncertainty`, below the model, and is named here for the stages above). It imports
only `mechanics`, `spec`, pydantic and numpy, so check, replay, report and batch read plans without
the compiler.
"""

from pivotspec.spec.uncertainty import (
    JointSet,
    MarginInfo,
    UncertaintySet,
    joint_set,
    joint_sets,
    margin_sets,
    register,
    uncertainty_set,
    uncertainty_sets,
    unregister,
)

from .certificate import CERTIFICATE_FILE, CERTIFICATE_FORMAT, Certificate, Check, LPRecord, LPSolve, Verdict
from .inputs import MAX_PLAN_BYTES, PlanInputError, load_plan, plan_problem, plan_task, read_model, read_plan
from .plan import (
    KNOT_FIELDS,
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
    margins_model,
)
from .problem import Problem, problem_from_spec
from .state import MarginState, margin_state

__all__ = [
    "CERTIFICATE_FILE",
    "CERTIFICATE_FORMAT",
    "KNOT_FIELDS",
    "MAX_PLAN_BYTES",
    "PLAN_FILE",
    "PLAN_FORMAT",
    "Certificate",
    "Check",
    "Intervals",
    "JointSet",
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
    "joint_set",
    "joint_sets",
    "knots_from_arrays",
    "load_plan",
    "margin_sets",
    "margin_state",
    "margins_model",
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
