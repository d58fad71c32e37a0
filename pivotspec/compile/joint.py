"""A joint box (docs/joint-uncertainty.md) on top of the trajectory: the vertex counterpart, no lower level.

At every margin knot k in K the box of size s = t- (eps in [-k s, k s], z in [-s, s]) must satisfy
its kind's vertex conditions (`UncertaintySet.vertex_conditions`); t+ = k t- is its eps half-width.
The tolerated sizes of one knot form an interval [0, s*_k] (boxes nest), so maximising t- under
the conditions of every knot gives t- = min_k s*_k, the worst case, exactly.
"""

from __future__ import annotations

import numpy as np
import pyomo.core as pyo

from pivotspec.model import Problem, joint_set, margin_state
from pivotspec.model.constraints import finger_force, positions

from .robust import SIGNS, RobustComponents


def add_joint_objective(m: pyo.ConcreteModel, prob: Problem) -> RobustComponents:
    """t- (the box's z half-width), t+ = k t- (its eps half-width), the vertex rows of every knot, max t-."""
    u = joint_set(prob.uncertainty)
    m.t = pyo.Var(list(SIGNS), bounds=(0.0, None), doc="the joint box's half-widths: t+ eps [N], t- z [m or -]")
    m.joint_ratio = pyo.Constraint(expr=m.t["plus"] == u.ratio(prob) * m.t["minus"])
    rows = {
        k: u.vertex_conditions(prob, positions(m, prob, k), *finger_force(m, k), m.t["minus"])
        for k in prob.margin_knots
    }
    n_rows = len(next(iter(rows.values())))
    m.joint_vertices = pyo.Constraint(list(rows), range(n_rows), rule=lambda m, k, j: rows[k][j][1] >= 0)
    m.objective = pyo.Objective(expr=m.t["minus"], sense=pyo.maximize)
    m.scaling_factor = pyo.Suffix(direction=pyo.Suffix.EXPORT)
    m.scaling_factor[m.objective] = 1.0 / u.scale(prob)
    m.scaling_factor[m.t["minus"]] = 1.0 / u.scale(prob)
    m.scaling_factor[m.t["plus"]] = 1.0 / abs(prob.mg)
    return RobustComponents(m.t, rows={"vertices": m.joint_vertices})


def start_joint(m: pyo.ConcreteModel, prob: Problem, robust: RobustComponents) -> None:
    """t- at the worst box size of the current trajectory (feasible for every vertex row), t+ = k t-."""
    u = joint_set(prob.uncertainty)
    state = margin_state(prob, *([pyo.value(v[k]) for k in prob.knots] for v in (m.theta, m.p_y, m.f_nP, m.f_tP)))
    _, s = u.closed_forms(prob, state.pos, state.f_x, state.f_y)
    worst = float(np.nanmin(np.atleast_1d(s))) if np.any(np.isfinite(s)) else 0.0
    robust.t["minus"].set_value(max(worst, 0.0))
    robust.t["plus"].set_value(u.ratio(prob) * max(worst, 0.0))
