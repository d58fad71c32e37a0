"""Initial points: a feasible quasi-static sweep (model.md 2.5: good starts are part of compiling).

The sweep turns theta from start to goal along an angle schedule (linear by default) and, at every
knot, picks a static equilibrium from the exact one-parameter family of force splits
(`mechanics.static_force_interval`), keeping the finger where it is, or from knot 1 on at a
preferred position, and moving it only where that position admits no equilibrium. The schedules
and preferred positions are the multi-start's diverse starts (`pivotspec.pipeline.multistart`).
"""

from __future__ import annotations

import numpy as np
import pyomo.core as pyo

from pivotspec import mechanics
from pivotspec.model import Problem

KNOT_VARS = ("theta", "cos_theta", "sin_theta", "p_y", "f_nP", "f_tP", "f_nA", "f_nB")
INTERVAL_VARS = ("omega", "p_dot_plus", "p_dot_minus")


def _equilibrium_at(prob: Problem, theta: float, p_y: float):
    """(f_nA, f_nB, f_nP, f_tP) [N] in the middle of the equilibrium family at (theta, p_y), or None."""
    interval = mechanics.static_force_interval(
        prob.geom, theta, p_y, prob.mu_A, prob.mu_B, prob.mu_P_plan, prob.mg, prob.f_u, prob.f_P_max
    )
    if interval is None:
        return None
    f_nB = 0.5 * (interval[0] + interval[1])
    f_nA, f_nP, f_tP = mechanics.static_forces_at(prob.geom, theta, p_y, f_nB, prob.mu_A, prob.mu_B, prob.mg)
    return f_nA, f_nB, f_nP, f_tP


#: angle schedules s(u) on u in [0, 1] (fraction of the horizon) -> fraction of the turn; their
#: steepest rates (1, 1.5, 2, 2 times the mean) stay inside the default omega_max = 3 times the mean
SCHEDULES = {
    "linear": lambda u: u,
    "smooth": lambda u: u * u * (3.0 - 2.0 * u),  # slow start and end
    "early": lambda u: 1.0 - (1.0 - u) ** 2,  # fast start
    "late": lambda u: u * u,  # fast end
}


def quasi_static_sweep(prob: Problem, p_y: float | None = None, schedule: str = "linear") -> dict[str, np.ndarray]:
    """Per-knot and per-interval arrays of a quasi-static pivot; knots without any equilibrium on the
    finger face keep the previous forces (IPOPT repairs them).

    `p_y` (fraction of the finger face w_F from its bottom edge, None: the start's position) is where
    the finger goes from knot 1 on; `schedule` (a key of `SCHEDULES`) how theta turns.
    """
    theta = np.linspace(prob.theta_start, prob.theta_goal, prob.N + 1)
    if schedule != "linear":  # the linear sweep stays linspace's, bit for bit (the default start)
        theta = prob.theta_start + (prob.theta_goal - prob.theta_start) * SCHEDULES[schedule](
            np.linspace(0.0, 1.0, prob.N + 1)
        )
    d = prob.edge_distance or 0.0  # finger positions the plan may use (docs/execution.md E2)
    candidates = np.linspace(d, prob.geom.w_F - d, 41)
    p_y_knots = np.empty_like(theta)
    forces = np.zeros((prob.N + 1, 4))
    current = prob.p_y_start
    preferred = None if p_y is None else float(np.clip(p_y * prob.geom.w_F, d, prob.geom.w_F - d))
    for k, th in enumerate(theta):
        # prefer the current (or preferred) finger position, then the nearest one that admits an equilibrium
        want = current if preferred is None or not k else preferred
        order = [want] + sorted(candidates, key=lambda c: abs(c - want)) if k else [current]
        found = next(((c, f) for c in order if (f := _equilibrium_at(prob, th, c)) is not None), None)
        if found is not None:
            current, forces[k] = found[0], found[1]
        elif k:
            forces[k] = forces[k - 1]
        p_y_knots[k] = current
    dp = np.diff(p_y_knots) / prob.dt
    return {
        "theta": theta,
        "cos_theta": np.cos(theta),
        "sin_theta": np.sin(theta),
        "p_y": p_y_knots,
        "f_nA": forces[:, 0],
        "f_nB": forces[:, 1],
        "f_nP": forces[:, 2],
        "f_tP": forces[:, 3],
        "omega": np.diff(theta) / prob.dt,
        "p_dot_plus": np.maximum(dp, 0.0),
        "p_dot_minus": np.maximum(-dp, 0.0),
    }


def trajectory_vars(m: pyo.ConcreteModel) -> dict[str, pyo.Var]:
    """The trajectory variables of a model built by `build_trajectory`, by name."""
    return {name: m.component(name) for name in KNOT_VARS + INTERVAL_VARS}


def trajectory_values(trajectory: dict[str, pyo.Var]) -> dict[str, np.ndarray]:
    """The values of trajectory variables (a solved or initialised model's) as arrays."""
    return {name: np.array([pyo.value(v) for v in var.values()]) for name, var in trajectory.items()}


def set_trajectory(trajectory: dict[str, pyo.Var], values: dict[str, np.ndarray]) -> None:
    """Initialise the trajectory variables from arrays (fixed variables keep their value), clipped
    into the variables' bounds so IPOPT starts from an interior-consistent point."""
    for name, var_ in trajectory.items():
        for var, value in zip(var_.values(), values[name], strict=True):
            if not var.fixed:
                lo, hi = var.bounds
                var.set_value(float(np.clip(value, -np.inf if lo is None else lo, np.inf if hi is None else hi)))


def trajectory_from_plan(plan) -> dict[str, np.ndarray]:
    """The trajectory arrays of a `Plan` (e.g. to warm-start another formulation from it)."""
    knots, intervals = plan.knots, plan.intervals
    theta = np.asarray(knots.theta, dtype=float)
    values = {name: np.asarray(getattr(knots, name), dtype=float) for name in ("p_y", "f_nP", "f_tP", "f_nA", "f_nB")}
    values.update({name: np.asarray(getattr(intervals, name), dtype=float) for name in INTERVAL_VARS})
    return {"theta": theta, "cos_theta": np.cos(theta), "sin_theta": np.sin(theta), **values}
