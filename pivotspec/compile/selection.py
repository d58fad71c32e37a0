"""The selection problem (docs/selection.md): which of the plans with the optimal worst case is *the* plan.

The robust objective (eq. 17, or the benchmark's 13a for none of them) sees only the worst knot, so
the optimal plans form a set, and the point IPOPT lands on in it moves with rounding (a 1e-9 change
of the mass moved gear 1's plan by 0.075 rad and 7.4 N). The selection problem keeps the primary
optimum and picks one member of that set by the spec's criterion (`CRITERIA`):

    minimise   C                              margins (default): sum ((c - y_k) / c)^2 + 0.1 (13a);
                                              effort: (13a); smooth: (13a) + force and turn changes
    subject to (13b), (13c)                   (the trajectory of model.md 2)
               a_j(x_k) t_held <= b_j(x_k)    every k in K, row j, side (every knot's LP admits t_held;
                                              for `margins` on y_k >= t_held: a_j(x_k) y_k <= b_j(x_k))

with t_held = (1 - SLACK) t* from the primary solve. "Every LP admits t_held" is the primary's own
feasible set at t = t_held written without lower-level variables: each knot's LP (15c, d) is
`max y s.t. a_j y <= b_j`, whose optimum is >= t_held iff y = t_held is feasible (one-dimensional,
feasible sets are intervals [0, y*]). So the selection problem is the same for the `kkt` and the
`aligned` path and carries no lower-level multipliers, the degenerate ones that made the kkt path
chaotic. A joint box (vertex kinds) holds its box size s = t- the same way through its vertex rows.
"""

from __future__ import annotations

import numpy as np
import pyomo.core as pyo

from pivotspec.model import Problem, uncertainty_set
from pivotspec.model.constraints import finger_force, positions

from .data import DataView, as_problem, numbers
from .initial import set_trajectory, trajectory_vars
from .robust import SIGNS, margin_lp
from .trajectory import build_trajectory, tracking_cost

#: the primary optimum t* is held at (1 - SLACK) t*: a margin 1e-7 below the optimum (relative),
#: well inside the 1e-6 that results may differ by, gives the held set an interior where the
#: optimal set itself may be a single point (docs/selection.md)
SLACK = 1e-7


def held_margins(t_plus: float, t_minus: float) -> dict[str, float]:
    """t_held by side ("plus", "minus"; N, m or -, the kind's unit) from the primary optimum t*."""
    return {"plus": (1.0 - SLACK) * max(t_plus, 0.0), "minus": (1.0 - SLACK) * max(t_minus, 0.0)}


def _lower_level_rows(m: pyo.ConcreteModel, prob: Problem, y) -> pyo.Constraint:
    """Every knot's lower level admits the margin y(side, k) (a held float, or a variable of
    `m.margin`): a_j(x_k) y <= b_j(x_k) for its LP rows (15c, d) or, for a joint box (one size per
    knot, its "minus" side), its vertex conditions g >= 0 at s = y. y >= 0 and rows that hold for
    every plan (the cap against a held margin) are left out: Pyomo refuses a constant row."""
    u = uncertainty_set(prob.uncertainty)
    K = list(prob.margin_knots)
    if u.lower_level == "vertex":
        rows = {k: u.vertex_conditions(prob, positions(m, prob, k), *finger_force(m, k), y("minus", k)) for k in K}
        return pyo.Constraint(K, range(len(rows[K[0]])), rule=lambda m, k, j: _nontrivial(-rows[k][j][1]))
    lps = {k: margin_lp(m, prob, prob.uncertainty, k) for k in K}

    def rule(m, side, k, j):
        rows = lps[k].rows(SIGNS[side])
        if j >= len(rows) or rows[j].name == "nonneg":
            return pyo.Constraint.Skip
        return _nontrivial(rows[j].a * y(side, k) - rows[j].b)

    n_rows = max(len(lp.rows(sign)) for lp in lps.values() for sign in SIGNS.values())
    return pyo.Constraint(list(SIGNS), K, range(n_rows), rule=rule)


def _nontrivial(expr):
    """expr <= 0 as a Pyomo row, skipped where it does not depend on the plan (a cap against a held
    margin: true for every plan, and Pyomo refuses a constant row)."""
    if not hasattr(expr, "is_constant") or expr.is_constant():
        return pyo.Constraint.Skip
    return expr <= 0


def selection_data(prob: Problem, held: dict[str, float]) -> dict[str, float]:
    """The selection problem's own data by name: t_held (`held_<side>`) and the `margins` targets
    (`target_<side>`), the kind's SI unit."""
    return {
        **{f"held_{side}": t for side, t in held.items()},
        **{f"target_{side}": c for side, c in margin_targets(prob, held).items()},
    }


def selection_claims(prob: Problem, held: dict[str, float]) -> dict:
    """What the selection MPEC claims of its plan, in plan.json's `mpec` form: every knot's LP admits
    t_held (y_k = t_held is feasible for it, as an aligned y_k is), so the worst case is at least it.
    The check holds these claims to the LP re-solves like any MPEC's (docs/certificate.md)."""
    K = list(prob.margin_knots)
    return {
        "stage": "selection",
        "uncertainty": prob.uncertainty,
        "reformulation": prob.reformulation,
        "t_plus": held["plus"],
        "t_minus": held["minus"],
        "y_plus": [held["plus"]] * len(K),
        "y_minus": [held["minus"]] * len(K),
    }


def smoothness_cost(m: pyo.ConcreteModel, prob: Problem):
    """(13a) plus the changes of the finger force and of the rotation rate, weighted as (13a) weighs
    the force and the angle: sum_k R (u_k+1 - u_k)^2 + Q_theta (theta_k+1 - 2 theta_k + theta_k-1)^2 (SI)."""
    r_n, r_t = prob.R
    steps = list(prob.intervals)
    force = sum(r_n * (m.f_nP[k + 1] - m.f_nP[k]) ** 2 + r_t * (m.f_tP[k + 1] - m.f_tP[k]) ** 2 for k in steps)
    turn = sum(prob.Q[0] * (m.theta[k + 1] - 2 * m.theta[k] + m.theta[k - 1]) ** 2 for k in steps[1:])
    return tracking_cost(m, prob) + force + turn


#: weight of (13a) in the `margins` criterion: small beside the margins' term (|K| knots and two
#: sides, each up to 1), large enough to make the plan isolated where the margins leave it free: at
#: 0.01 the selection of specs/exec/peg1-bilevel-mass.yaml reached two local minima (criterion 0.399
#: and 0.260) under a 1e-9 change of the mass, at 0.1 the same one (0.3508) in half the iterations
MARGINS_EFFORT = 1e-1
#: the `margins` criterion raises every knot's margin up to TARGET times the held worst case
TARGET = 2.0


def margin_targets(prob: Problem, held: dict[str, float]) -> dict[str, float]:
    """By side, the margin the `margins` criterion raises every knot toward (the kind's SI unit):
    TARGET x the held worst case, at most the kind's cap (where the LPs have one)."""
    u = uncertainty_set(prob.uncertainty)
    cap = u.cap(prob) if u.lower_level == "lp" else None
    out = {}
    for side, t in held.items():
        target = TARGET * t if t > 0 else u.scale(prob)
        out[side] = min(target, cap) if cap is not None else target
    return out


def margins_cost(m: pyo.ConcreteModel, prob: Problem):
    """sum over K and the sides of ((c - y_k) / c)^2, y_k knot k's margin variable (`m.margin`: at most
    its LP optimum, at least t_held; a joint box: its size), c its side's target (`margin_targets`):
    every knot's margin raised toward c, the lowest most; plus MARGINS_EFFORT x (13a)."""
    shortfall = sum(((m.margin_target[side] - y) / m.margin_target[side]) ** 2 for (side, _), y in m.margin.items())
    return shortfall + MARGINS_EFFORT * tracking_cost(m, prob)


#: the selection criteria by the spec's `robustness.selection` (docs/selection.md), each strictly
#: convex in the angle and the finger force
CRITERIA = {"effort": tracking_cost, "smooth": smoothness_cost, "margins": margins_cost}


def _margin_variables(m: pyo.ConcreteModel, prob: Problem, held: dict[str, float]) -> pyo.Var:
    """`m.margin[side, k]`, the `margins` criterion's margin of knot k (the kind's SI unit, at least
    t_held; a joint box has one size per knot, its "minus" side), and `m.margin_target` by side
    (of a `DataView`: its data `target_<side>`, and t_held a bound the engine sets)."""
    sides = ["minus"] if uncertainty_set(prob.uncertainty).lower_level == "vertex" else list(SIGNS)
    targets = margin_targets(numbers(prob), {side: held[side] for side in sides})
    m.margin_target = {side: prob.data[f"target_{side}"] for side in sides} if isinstance(prob, DataView) else targets
    m.margin = pyo.Var(
        sides,
        list(prob.margin_knots),
        initialize=lambda m, side, k: held[side],
        bounds=lambda m, side, k: (held[side], None),
        doc="margin of knot k by side, the kind's SI unit",
    )
    return m.margin


def build_selection(
    prob: Problem | DataView, start: dict[str, np.ndarray], held: dict[str, float]
) -> pyo.ConcreteModel:
    """The selection problem of `prob` at the held margins, started from `start` (trajectory arrays);
    of a `DataView` (compile.data), with t_held and the targets as its data `held_<side>`, `target_<side>`."""
    if isinstance(prob, DataView):
        prob.add_data(selection_data(numbers(prob), held))
    m = build_trajectory(prob)
    view = as_problem(prob)
    if prob.uncertainty != "none":
        margin = _margin_variables(m, view, held) if prob.selection == "margins" else None
        t_held = (lambda side: prob.data[f"held_{side}"]) if isinstance(prob, DataView) else held.__getitem__
        m.held_margins = _lower_level_rows(
            m, view, (lambda side, k: margin[side, k]) if margin is not None else (lambda side, k: t_held(side))
        )
        # the rows are in the margins' units (CoM: O(1e-3) m): scaled as the robust objective's
        m.scaling_factor = pyo.Suffix(direction=pyo.Suffix.EXPORT)
        for data in [*m.held_margins.values(), *(margin.values() if margin is not None else ())]:
            m.scaling_factor[data] = 1.0 / uncertainty_set(prob.uncertainty).scale(numbers(prob))
    m.objective = pyo.Objective(expr=CRITERIA[prob.selection](m, view), sense=pyo.minimize)
    set_trajectory(trajectory_vars(m), start)
    return m
