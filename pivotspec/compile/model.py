"""Compile a `Problem` into a Pyomo MPEC with a good start, and map a solved model back to a `Plan`."""

from __future__ import annotations

import numpy as np
import pyomo.environ as pyo

from pivotspec import mechanics

from .initial import quasi_static_sweep, set_trajectory, trajectory_values
from pivotspec.model import Intervals, Plan, Problem, closed_form_margins, knots_from_arrays
from .robust import SIGNS, add_robust_objective, margin_lp
from .trajectory import build_trajectory, tracking_cost


def compile_problem(prob: Problem, start: dict[str, np.ndarray] | None = None) -> pyo.ConcreteModel:
    """The MPEC of `prob`: benchmark (13) for uncertainty `none`, else the bilevel problem (17).

    `start` (trajectory arrays, e.g. a solved benchmark plan) initialises the trajectory; by default
    the quasi-static sweep does. Lower-level values start at their exact LP optima at that point.
    """
    m = build_trajectory(prob)
    if prob.uncertainty == "none":
        m.objective = pyo.Objective(expr=tracking_cost(m, prob), sense=pyo.minimize)
    else:
        add_robust_objective(m, prob)
    set_trajectory(m, quasi_static_sweep(prob) if start is None else start)
    if prob.uncertainty != "none":
        _start_lower_levels(m, prob)
    return m


def _start_lower_levels(m: pyo.ConcreteModel, prob: Problem) -> None:
    """t at the worst case of the current trajectory; for `kkt` also y_k at each LP optimum and w
    on its binding row."""
    for side, sign in SIGNS.items():
        best = {}
        for k in prob.margin_knots:
            rows = [mechanics.Row(pyo.value(r.a), pyo.value(r.b), r.name) for r in margin_lp(m, prob, prob.uncertainty, k).rows(sign)]
            value = mechanics.lp1d_max(rows)
            best[k] = max(0.0, float(value)) if np.isfinite(value) else 0.0
            if prob.reformulation == "kkt":
                getattr(m, f"y_{side}")[k].set_value(best[k])
                j = mechanics.binding_row(rows)
                for i, w in getattr(m, f"lp_{side}_kkt")[k].lp.w.items():
                    w.set_value(1.0 / rows[j].a if i == j and j >= 0 else 0.0)
        m.t[side].set_value(min(best.values()))


def plan_from_model(m: pyo.ConcreteModel, prob: Problem, *, status: str, message: str, spec: dict,
                    solver: dict, versions: dict) -> Plan:  # fmt: skip
    """The Plan of a solved model: trajectory, closed-form margins of every type, the MPEC's own values."""
    values = trajectory_values(m)
    knots = knots_from_arrays(prob, values)
    mpec = {"objective": pyo.value(m.objective)}
    if prob.uncertainty != "none":
        mpec.update(
            uncertainty=prob.uncertainty,
            reformulation=prob.reformulation,
            t_plus=m.t["plus"].value,
            t_minus=m.t["minus"].value,
        )
        if prob.reformulation == "kkt":  # the aligned form has no per-knot lower-level values
            mpec.update(y_plus=[m.y_plus[k].value for k in prob.margin_knots], y_minus=[m.y_minus[k].value for k in prob.margin_knots])
    return Plan(
        status=status,
        message=message,
        spec=spec,
        knots=knots,
        intervals=Intervals(omega=values["omega"].tolist(), p_dot_plus=values["p_dot_plus"].tolist(), p_dot_minus=values["p_dot_minus"].tolist()),
        margins=closed_form_margins(prob, knots),
        mpec=mpec,
        solver=solver,
        versions=versions,
    )
