"""Checks of a plan's selection (docs/selection.md): the primary optimum kept, and the plan a KKT
point of the selection problem.

- `selection.solved`: the spec asked for a selection and the selection solve succeeded.
- `selection.primary`: the plan's worst-case margins of the planned kind (the closed forms, which
  the margin checks hold to the LP re-solves) are at least the primary optimum t* less the
  recorded slack, and that slack is at most `MAX_SLACK`: the selection lost no robustness.
- `selection.value`: the criterion (docs/selection.md: (13a), or (13a) with the smoothness terms)
  evaluated at the plan's values equals the recorded value.
- `selection.kkt`: the selection problem rebuilt from the problem definition (not the solver's
  model) at the plan's values is stationary: the gradient of (13a) is a combination of the
  gradients of the equalities and the active inequalities, bounds and complementarity sides, with
  multipliers of the right sign, found by bounded least squares. A complementarity pair with one
  side at zero keeps that side as an equality; a pair with both at zero keeps both (weak
  stationarity, which is what a relaxation's limit point guarantees). The residual is relative to
  the objective's gradient. The solver's own multipliers are not used.

`selection.value` and `selection.kkt` evaluate the selection problem's own expressions, built by the
compiler from the problem definition: they import it (Pyomo) when they run, so `import
pivotspec.check` and the check of a plan without a selection stay free of it.
"""

from __future__ import annotations

import math
import threading

import numpy as np
import scipy.sparse

from pivotspec.model import Check, Plan, Problem, uncertainty_set

from .tolerances import Tolerance

_PYOMO = threading.Lock()
#: largest slack a plan may claim to hold its primary optimum with: results may differ by 1e-6
MAX_SLACK = 1e-6
#: a row, bound or complementarity side this close to its bound (SI, relative to 1 + |bound|) counts
#: as active: the final relaxation eps = 1e-10 leaves degenerate pairs about sqrt(eps) = 1e-5 open
ACTIVE = 1e-5
KKT = Tolerance(
    1e-6, "docs/selection.md: stationarity of the selection problem, relative to the criterion's largest gradient entry"
)
VALUE = Tolerance(1e-9, "docs/selection.md: the recorded selection value, relative")


def selection_checks(plan: Plan, prob: Problem) -> list[Check]:
    """The selection checks, or none for a plan whose spec asks for no selection. A plan without a
    successful selection (written by hand, or whose selection solve failed) gets a warning: its
    margins may be certified, but it is not the canonical plan of its spec."""
    if prob.selection == "none" or prob.uncertainty == "none":
        return []
    sel = plan.selection
    if sel is None or sel.status != "optimal":
        why = (
            "the plan records no selection" if sel is None else f"its selection solve ended {sel.status}: {sel.message}"
        )
        return [
            Check(
                name="selection.solved",
                value=None,
                tolerance=0.0,
                verdict="warn",
                source="docs/selection.md",
                unit="-",
                knot=None,
                at=None,
                detail=f"robustness.selection is {prob.selection!r} but {why}: not the canonical plan",
            )
        ]
    try:
        with _PYOMO:  # Pyomo's expression building is not thread-safe (a Dask worker certifies in threads)
            m = _selection_model(plan, prob)
            value, kkt = _value(plan, m), _stationarity(m)
        return [_primary(plan, prob), value, kkt]
    except (OverflowError, ValueError, ZeroDivisionError) as exc:  # a hand-edited 1e308 N: the criterion overflows
        return [
            _primary(plan, prob),
            Check(
                name="selection.kkt",
                value=None,
                tolerance=KKT.value,
                unit="-",
                verdict="fail",
                knot=None,
                at=None,
                source=KKT.source,
                detail=f"the selection problem cannot be evaluated at the plan: {exc}",
            ),
        ]


def _primary(plan: Plan, prob: Problem) -> Check:
    """Worst margins >= (1 - slack) t* by side (the value: the largest shortfall, in the kind's SI
    unit, within the margin tolerance), and slack <= MAX_SLACK."""
    sel, u = plan.selection, uncertainty_set(prob.uncertainty)
    assert sel is not None  # selection_checks checks only a plan with a selection
    shortfall, where = -math.inf, None
    for side, info in zip(("plus", "minus"), u.margins):
        worst = plan.margins.worst[info.field]
        gap = math.inf if worst.value is None else (1.0 - sel.slack) * sel.primary[side] - worst.value
        if gap > shortfall:
            shortfall, where = gap, worst.knot
    ok = sel.slack <= MAX_SLACK and shortfall <= u.tolerance
    return Check(
        name="selection.primary",
        value=shortfall if math.isfinite(shortfall) else None,
        tolerance=u.tolerance,
        unit=u.si_unit,
        verdict="pass" if ok else "fail",
        knot=where,
        at=None if where is None else "knot",
        source=f"docs/selection.md: margins >= (1 - slack) x the primary optimum, slack <= {MAX_SLACK:g}",
        detail=f"slack {sel.slack:g}; primary t+* {sel.primary['plus']:.10g}, t-* {sel.primary['minus']:.10g}",
    )


def _value(plan: Plan, m) -> Check:
    """The criterion of the selection problem `m` (loaded with the plan's values) against the recorded value."""
    import pyomo.core as pyo

    assert plan.selection is not None  # selection_checks checks only a plan with a selection
    recorded = plan.selection.value
    cost = float(pyo.value(next(m.component_data_objects(pyo.Objective, active=True))))
    diff = math.inf if recorded is None else abs(cost - recorded) / max(abs(cost), 1.0)
    return Check(name="selection.value", value=diff if math.isfinite(diff) else None, tolerance=VALUE.value, unit="-",
                 verdict="pass" if diff <= VALUE.value else "fail", knot=None, at=None, source=VALUE.source,
                 detail=f"{plan.selection.rule} criterion of the plan {cost:.12g}, recorded {recorded}")  # fmt: skip


def _selection_model(plan: Plan, prob: Problem):
    """The selection problem rebuilt from the problem definition, holding the plan's own values."""
    from pivotspec.compile.initial import trajectory_from_plan
    from pivotspec.compile.selection import build_selection

    assert plan.selection is not None  # selection_checks checks only a plan with a selection
    values = trajectory_from_plan(plan)
    m = build_selection(prob, values, plan.selection.held)
    for name, array in values.items():  # unclipped: build_selection clips its start into the bounds
        for var, value in zip(m.component(name).values(), array, strict=True):
            if not var.fixed:
                var.set_value(float(value), skip_validation=True)
    if prob.selection == "margins":  # each knot's margin variable at its optimum: the LP's, up to the target
        fields = dict(zip(("plus", "minus"), (info.field for info in uncertainty_set(prob.uncertainty).margins)))
        for (side, k), var in m.margin.items():
            closed = plan.margins.of(fields[side])[plan.margins.knots.index(k)]  # None: the LP is infeasible
            var.set_value(var.lb if closed is None else min(float(closed), m.margin_target[side]), skip_validation=True)
    return m


def _gap(side) -> float | None:
    """How far one complementarity side (`pivotspec.solve.reformulation.Side`) is from its bound (None for a free
    side)."""
    import pyomo.core as pyo

    value = pyo.value(side.body)
    if side.lower is not None:
        return value - pyo.value(side.lower)
    if side.upper is not None:
        return pyo.value(side.upper) - value
    return None


class _Rows:
    """Gradient rows g_i (as {variable index: derivative}) with multiplier bounds, for grad f = sum lambda_i g_i."""

    def __init__(self, index: dict):
        self.index = index
        self.rows: list[dict[int, float]] = []
        self.lower: list[float] = []

    def add(self, expr, sign: float, free: bool) -> None:
        """The row sign * grad(expr); its multiplier >= 0 unless `free`."""
        from pyomo.core.expr.calculus.derivatives import Modes, differentiate
        from pyomo.core.expr.visitor import identify_variables

        wrt = [v for v in identify_variables(expr) if not v.fixed]
        if not wrt:
            return
        grads = differentiate(expr, wrt_list=wrt, mode=Modes.reverse_numeric)
        self.rows.append({self.index[id(v)]: sign * float(g) for v, g in zip(wrt, grads)})
        self.lower.append(-np.inf if free else 0.0)

    def add_bound(self, i: int, sign: float) -> None:
        self.rows.append({i: sign})
        self.lower.append(0.0)

    def matrix(self, n: int) -> scipy.sparse.csc_array:
        """The rows as the columns of a sparse n x rows matrix."""
        entries = [(i, j, g) for j, row in enumerate(self.rows) for i, g in row.items()]
        i, j, g = zip(*entries) if entries else ((), (), ())
        return scipy.sparse.csc_array((g, (i, j)), shape=(n, len(self.rows)))


def _least_residual(A: scipy.sparse.csc_array, signed: np.ndarray, grad: np.ndarray) -> np.ndarray:
    """|grad - A lambda| at the lambda that minimises its largest entry, lambda_j >= 0 where `signed`
    and free elsewhere: an LP (min t, -t <= A lambda - grad <= t), solved by HiGHS's simplex through
    CVXPY, the check's own LP stack (a dense QR of the ~700 x 900 system took seconds)."""
    from . import lp

    cp = lp.cp
    weights = cp.Variable(A.shape[1])
    scale = max(float(np.max(np.abs(grad))), 1e-300)  # the LP in units of the gradient
    rows = [weights[np.flatnonzero(signed)] >= 0] if signed.any() else []
    fit = cp.Problem(cp.Minimize(cp.norm(A @ weights - grad / scale, "inf")), rows)
    try:
        fit.solve(solver="HIGHS", **lp.SOLVER_OPTIONS["HIGHS"])
    except cp.error.SolverError:
        return np.full(len(grad), np.inf)
    if weights.value is None:
        return np.full(len(grad), np.inf)
    return np.abs(A @ weights.value * scale - grad)


def _near(gap: float, bound) -> bool:
    import pyomo.core as pyo

    return gap <= ACTIVE * (1.0 + abs(pyo.value(bound) if bound is not None else 0.0))


def _stationarity(m) -> Check:
    """The best multipliers of the selection problem `m` at its current values, and how far from
    stationary they leave it."""
    import pyomo.core as pyo

    from pivotspec.solve.reformulation import complementarity_pairs

    free = [v for v in m.component_data_objects(pyo.Var, descend_into=True, sort=True) if not v.fixed]
    rows = _Rows({id(v): i for i, v in enumerate(free)})
    for c in m.component_data_objects(pyo.Constraint, active=True, descend_into=True, sort=True):
        body = c.body
        if c.equality:
            rows.add(body, 1.0, free=True)
            continue
        value = pyo.value(body)
        if c.lower is not None and _near(value - pyo.value(c.lower), c.lower):
            rows.add(body, 1.0, free=False)  # body >= lower
        if c.upper is not None and _near(pyo.value(c.upper) - value, c.upper):
            rows.add(body, -1.0, free=False)  # upper >= body
    for pair in complementarity_pairs(m):
        gaps = [(side, _gap(side)) for side in (pair.first, pair.second)]
        active = [
            side
            for side, gap in gaps
            if gap is not None and _near(gap, side.lower if side.lower is not None else side.upper)
        ]
        for side in active:  # one side at zero: an equality there; both: weak stationarity (free multipliers)
            rows.add(side.body, 1.0, free=True)
    for i, v in enumerate(free):
        lo, hi = v.bounds
        if lo is not None and _near(v.value - lo, lo):
            rows.add_bound(i, 1.0)
        if hi is not None and _near(hi - v.value, hi):
            rows.add_bound(i, -1.0)
    grad = np.zeros(len(free))
    objective = _Rows(rows.index)
    objective.add(next(m.component_data_objects(pyo.Objective, active=True)).expr, 1.0, free=True)
    for i, g in objective.rows[0].items():
        grad[i] = g
    residual = _least_residual(rows.matrix(len(free)), np.isfinite(rows.lower), grad)
    scale = max(float(np.max(np.abs(grad))), 1e-300)
    worst = int(np.argmax(np.where(np.isnan(residual), np.inf, residual)))
    value = float(residual[worst] / scale)
    return Check(
        name="selection.kkt",
        value=value,
        tolerance=KKT.value,
        unit="-",
        verdict="pass" if value <= KKT.value else "fail",
        knot=None,
        at=None,
        source=KKT.source,
        detail=f"{len(rows.rows)} active rows, worst at variable {free[worst].name}",
    )
