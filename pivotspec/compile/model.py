"""Compile a `Problem` into a Pyomo MPEC with a good start, and map a solved model back to a `Plan`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pyomo.core as pyo

from pivotspec import mechanics
from pivotspec.model import Intervals, Plan, Problem, closed_form_margins, knots_from_arrays, uncertainty_set

from .data import DataView, as_problem, numbers
from .initial import quasi_static_sweep, set_trajectory, trajectory_values, trajectory_vars
from .joint import add_joint_objective, start_joint
from .robust import SIGNS, RobustComponents, add_robust_objective
from .trajectory import build_trajectory, tracking_cost


@dataclass(frozen=True)
class CompiledMPEC:
    """A compiled problem: the Pyomo model and its components by role.

    `trajectory` maps each trajectory variable's name (theta, f_nP, omega, ...) to its Pyomo
    variable; `robust` holds t, y and w of the bilevel objective (None for the benchmark (13)).
    Extraction and warm starts go through these references, never through component names.
    """

    model: pyo.ConcreteModel
    problem: Problem
    trajectory: dict[str, pyo.Var]
    robust: RobustComponents | None

    @property
    def solver_overrides(self) -> dict:
        """Solver-profile overrides this formulation needs (`solve_mpec(**overrides)`).

        A bilevel problem (17), in either reformulation, skips the homotopy's polish stage
        (products <= 0): its eps = 1e-10 point certifies, pairs within 1e-5 included (issue 15).
        The polish cost up to 60 % of the IPOPT time of a shipped kkt plan, gave up on 3 of the 18
        shipped and execution-ready plans (gear1-bilevel-mass after 129 iterations, gear2-bilevel-com
        and exec/peg1-bilevel-com at its 500-iteration limit), and where it finished it moved the
        objective by at most 5.6e-10 (docs/mpec-engine.md). The
        benchmark plan (13) keeps it: it is cheap there, and the bilevel stage starts from that plan.
        """
        if self.robust is not None:
            return {"schedule": {"polish": False}}
        return {}


def compile_problem(prob: Problem | DataView, start: dict[str, np.ndarray] | None = None) -> CompiledMPEC:
    """The MPEC of `prob`: benchmark (13) for uncertainty `none`, else the bilevel problem (17).

    `start` (trajectory arrays, e.g. a solved benchmark plan) initialises the trajectory; by default
    the quasi-static sweep does. Lower-level values start at their exact LP optima at that point.
    A `DataView` compiles the problem with its data as variables (compile.data, for a Planner).
    """
    m = build_trajectory(prob)
    view, robust = as_problem(prob), None
    if prob.uncertainty == "none":
        m.objective = pyo.Objective(expr=tracking_cost(m, view), sense=pyo.minimize)
    elif uncertainty_set(prob.uncertainty).lower_level == "vertex":  # a joint box (docs/joint-uncertainty.md)
        robust = add_joint_objective(m, view)
    else:
        robust = add_robust_objective(m, view)
    compiled = CompiledMPEC(m, numbers(prob), trajectory_vars(m), robust)
    set_trajectory(compiled.trajectory, quasi_static_sweep(numbers(prob)) if start is None else start)
    if robust is not None and "vertices" in robust.rows:
        start_joint(m, view, robust)
    elif robust is not None:
        start_lower_levels(compiled)
    return compiled


def start_lower_levels(c: CompiledMPEC) -> None:
    """t at the worst case of the current trajectory, y_k at each LP optimum and, for `kkt`, w on
    its binding row."""
    prob, robust = c.problem, c.robust
    assert robust is not None  # compile_problem starts the lower levels of a robust problem only
    for side, sign in SIGNS.items():
        best = {}
        for k in prob.margin_knots:
            rows = [mechanics.Row(pyo.value(r.a), pyo.value(r.b), r.name) for r in robust.lps[k].rows(sign)]
            value = mechanics.lp1d_max(rows)
            best[k] = max(0.0, float(value)) if np.isfinite(value) else 0.0
            robust.y[side][k].set_value(best[k])
            if side in robust.w:
                j = mechanics.binding_row(rows)
                for i, w in robust.w[side][k].items():
                    w.set_value(1.0 / rows[j].a if i == j and j >= 0 else 0.0)
        robust.t[side].set_value(min(best.values()))


def plan_from_model(c: CompiledMPEC, *, status: str, message: str, spec: dict, solver: dict, versions: dict) -> Plan:
    """The Plan of a solved model: trajectory, closed-form margins of every kind, the MPEC's own values."""
    prob = c.problem
    values = trajectory_values(c.trajectory)
    knots = knots_from_arrays(prob, values)
    mpec = {"objective": pyo.value(c.model.objective)}
    if c.robust is not None:
        mpec.update(
            uncertainty=prob.uncertainty,
            reformulation=prob.reformulation,
            t_plus=c.robust.t["plus"].value,
            t_minus=c.robust.t["minus"].value,
        )
        mpec.update({f"y_{side}": [y[k].value for k in prob.margin_knots] for side, y in c.robust.y.items()})
    return Plan(
        status=status,
        message=message,
        spec=spec,
        knots=knots,
        intervals=Intervals(
            omega=values["omega"].tolist(),
            p_dot_plus=values["p_dot_plus"].tolist(),
            p_dot_minus=values["p_dot_minus"].tolist(),
        ),
        margins=closed_form_margins(prob, knots),
        mpec=mpec,
        solver=solver,
        versions=versions,
    )
