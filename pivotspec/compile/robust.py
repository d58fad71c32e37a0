"""The robust bilevel formulation (eqs. 15-17, model.md 3.3-3.5) on top of the trajectory.

For every margin knot k in K and both directions, a lower-level LP `max y s.t. a_j y <= b_j`
whose rows come from the registered kind's `rows` (the same rows the checker re-solves). Two
reformulations:

- `kkt` (the paper's, eq. 16): each LP replaced by its KKT conditions via `LowerLevelLP`;
- `aligned`: each LP replaced by its feasibility rows only, on a margin variable y_k per knot
  (a_j y_k <= b_j, y_k >= 0) with the epigraph t <= y_k. Each LP's feasible set is the interval
  [l_k, y*_k(x)], and maximising t+ + alpha t- pushes the y_k that set the worst case to y*_k:
  the same optimal worst case without multipliers or complementarity (docs/reformulations.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import pyomo.core as pyo

from pivotspec import mechanics
from pivotspec.model import Problem, uncertainty_set
from pivotspec.model.constraints import finger_force, positions

from .data import numbers
from .lowerlevel import LowerLevelLP

SIGNS = {"plus": "+", "minus": "-"}


def margin_lp(m: pyo.ConcreteModel, prob: Problem, kind: str, k: int) -> mechanics.MarginLP:
    """The "+" and "-" lower-level LPs of the registered kind `kind` at knot k as Pyomo expressions (eqs. 15c, d)."""
    return uncertainty_set(kind).rows(prob, positions(m, prob, k), *finger_force(m, k))


@dataclass(frozen=True)
class RobustComponents:
    """The Pyomo components of the robust objective, by role (no look-up by name needed).

    `t`: worst-case margins t["plus"], t["minus"] over K (N, m or -, by kind); `lps[k]` knot k's
    "+" and "-" LPs as Pyomo expressions; `y[side][k]` the lower-level value at knot k (for `kkt` its
    LP optimum, for `aligned` a feasible value in [t, y*_k]); for `kkt`, `w[side][k]` the
    multipliers of its LP rows; for `aligned`, `rows[side]` the LP rows imposed on y.
    """

    t: pyo.Var
    lps: dict[int, mechanics.MarginLP] = field(default_factory=dict)
    y: dict[str, pyo.Var] = field(default_factory=dict)
    w: dict[str, dict[int, pyo.Var]] = field(default_factory=dict)
    rows: dict[str, pyo.Constraint] = field(default_factory=dict)


def _margin_variables(m: pyo.ConcreteModel, side: str, K: list, parts: RobustComponents, **bounds) -> pyo.Var:
    """y_k for k in K and the epigraph t <= y_k (17c): the worst case over K of one direction."""
    y = pyo.Var(K, initialize=0.0, doc=f"lower-level value y{SIGNS[side]}_k (N, m or -, by type)", **bounds)
    m.add_component(f"y_{side}", y)
    m.add_component(f"epigraph_{side}", pyo.Constraint(K, rule=lambda m, k: m.t[side] <= y[k]))
    parts.y[side] = y
    return y


def _aligned(m: pyo.ConcreteModel, side: str, lps: dict, parts: RobustComponents) -> None:
    # y_k feasible for knot k's LP (a_j y_k <= b_j, y_k >= 0 as a bound) and t <= y_k; one margin
    # variable per knot keeps each row's Jacobian local: imposing every knot's rows on t itself
    # (t-only rows) gives t a column of 3|K| rows, all active together at a flat worst case, and
    # IPOPT needed 2038 iterations (gear 1) or failed (gear 2) on it (docs/reformulations.md)
    K = list(lps)
    y = _margin_variables(m, side, K, parts, bounds=(0.0, None))

    def rule(m, k, j):
        row = lps[k].rows(SIGNS[side])[j]
        return pyo.Constraint.Skip if row.name == "nonneg" else row.a * y[k] <= row.b

    n_rows = len(lps[K[0]].rows(SIGNS[side]))
    parts.rows[side] = pyo.Constraint(K, range(n_rows), rule=rule)
    m.add_component(f"lp_{side}", parts.rows[side])


def _kkt(m: pyo.ConcreteModel, side: str, lps: dict, parts: RobustComponents) -> None:
    # eq. (16): y_k with stationarity -1 + sum_j w_j a_j = 0 and w_j complementing b_j - a_j y >= 0,
    # and the epigraph t <= y_k (17c); y >= 0 is the row (-1, 0) with its own multiplier
    K = list(lps)
    y = _margin_variables(m, side, K, parts)
    blocks = pyo.Block(K)
    m.add_component(f"lp_{side}_kkt", blocks)
    for k in K:
        rows = lps[k].rows(SIGNS[side])
        LowerLevelLP(blocks[k], "lp", [y[k]], [1.0], "max", rows=[([r.a], r.b) for r in rows], bounds_from_vars=False)
    parts.w[side] = {k: blocks[k].lp.w for k in K}


def add_robust_objective(m: pyo.ConcreteModel, prob: Problem) -> RobustComponents:
    """Lower levels for every k in K, epigraph variables t+, t- and `max t+ + alpha t-` (eq. 17)."""
    lps = {k: margin_lp(m, prob, prob.uncertainty, k) for k in prob.margin_knots}
    build = {"aligned": _aligned, "kkt": _kkt}[prob.reformulation]
    m.t = pyo.Var(list(SIGNS), bounds=(0.0, None), doc="worst-case margins t+ and t- over K (N, m or -, by type)")
    parts = RobustComponents(m.t, lps)
    for side in SIGNS:
        build(m, side, lps, parts)
    m.objective = pyo.Objective(expr=m.t["plus"] + prob.alpha * m.t["minus"], sense=pyo.maximize)
    _scale_margins(m, prob, parts)
    return parts


def _scale_margins(m: pyo.ConcreteModel, prob: Problem, parts: RobustComponents) -> None:
    # CoM margins are O(1e-3) m: without scaling IPOPT's stopping test sees a flat objective and
    # the last homotopy stages stall; the NL writer applies these factors and the engine undoes them
    unit = uncertainty_set(prob.uncertainty).scale(numbers(prob))
    m.scaling_factor = pyo.Suffix(direction=pyo.Suffix.EXPORT)
    m.scaling_factor[m.objective] = 1.0 / unit
    for comp in [parts.t, *(role.get(side) for side in SIGNS for role in (parts.y, parts.rows))]:
        if comp is not None:
            for data in comp.values():
                m.scaling_factor[data] = 1.0 / unit
