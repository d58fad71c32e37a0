"""Residual checks of a plan against the constraints of eq. (13) (compile/trajectory.py, model.md 2.3).

Every function returns `Check`s evaluated on the plan's own numbers: static equilibrium (1) with
the plan's frictions, slipping (4), the finger law (5) with the spec's pairing, the kinematics
between knots, bounds, boundary states and the consistency of recomputable fields.
"""

from __future__ import annotations

import math

import numpy as np

from pivotspec import mechanics
from pivotspec.model import Plan, Problem

from pivotspec.model import Check

from .worst import worst_check
from .tolerances import Tolerance


def _arrays(plan: Plan) -> dict[str, np.ndarray]:
    """Every knot and interval field of the plan as a float array."""
    groups = (plan.knots, plan.intervals)
    return {name: np.asarray(getattr(g, name), dtype=float) for g in groups for name in type(g).model_fields}


def _outside(x: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Distance of each value outside [lo, hi] (0 inside)."""
    return np.maximum(np.maximum(lo - x, x - hi), 0.0)


def equilibrium_checks(x: dict, prob: Problem, tol: dict[str, Tolerance]) -> list[Check]:
    """Eq. (1) with the plan's own f_tA, f_tB (N, N, N m) and the slipping equalities (4) (N), per knot."""
    res = mechanics.equilibrium_residuals_explicit(
        prob.geom, x["theta"], x["p_y"], x["f_nA"], x["f_tA"], x["f_nB"], x["f_tB"], x["f_nP"], x["f_tP"],
        prob.mu_A, prob.mu_B, prob.mg,
    )  # fmt: skip
    eq, slip = tol["equilibrium"], tol["slip"]
    return [
        worst_check("equilibrium.force_x", np.abs(res.force_x), eq, "N", at="knot", detail="eq. (1a): f_nA + f_tB + f_x"),
        worst_check("equilibrium.force_y", np.abs(res.force_y), eq, "N", at="knot", detail="eq. (1b): f_tA + f_nB + mg + f_y"),
        worst_check("equilibrium.moment_B", np.abs(res.moment_B), eq, "N m", at="knot", detail="eq. (1c): moments about B"),
        worst_check("slip.A", np.abs(res.slip_A), slip, "N", at="knot", detail="eq. (4): f_tA - mu_A f_nA"),
        worst_check("slip.B", np.abs(res.slip_B), slip, "N", at="knot", detail="eq. (4): f_tB + mu_B f_nB"),
    ]


def finger_checks(x: dict, prob: Problem, tol: dict[str, Tolerance]) -> list[Check]:
    """Eq. (5): interval k's slip rates complement the cone slacks of its paired knot; plain cone at the unpaired one."""
    paired = np.array([prob.paired_knot(k) for k in prob.intervals], dtype=int)
    slack_plus = prob.mu_P * x["f_nP"] - x["f_tP"]  # N, >= 0: the finger does not slide toward -t_P
    slack_minus = prob.mu_P * x["f_nP"] + x["f_tP"]
    pairing = f"interval k pairs with knot {'k+1' if prob.implicit_pairing else 'k'}"
    comp = tol["complementarity"]
    k0 = prob.unpaired_knot
    cone = max(-slack_plus[k0], -slack_minus[k0], 0.0)
    return [
        worst_check("finger.complementarity_plus", np.abs(np.minimum(x["p_dot_plus"], slack_plus[paired])), comp,
                    "m/s | N", at="interval", detail=f"|min(p_dot+, mu_P f_nP - f_tP)|, {pairing}"),
        worst_check("finger.complementarity_minus", np.abs(np.minimum(x["p_dot_minus"], slack_minus[paired])), comp,
                    "m/s | N", at="interval", detail=f"|min(p_dot-, mu_P f_nP + f_tP)|, {pairing}"),
        worst_check("finger.cone", [cone], tol["cone"], "N", at="knot", index=[k0],
                    detail="|f_tP| <= mu_P f_nP at the unpaired knot"),
    ]  # fmt: skip


def kinematics_checks(x: dict, prob: Problem, tol: dict[str, Tolerance]) -> list[Check]:
    """theta_{k+1} = theta_k + dt omega_k (rad), p_y,k+1 = p_y,k + dt (p_dot+ - p_dot-) (m), theta non-decreasing."""
    theta, p_y, dt = x["theta"], x["p_y"], prob.dt
    kin = tol["kinematics"]
    return [
        worst_check("kinematics.theta", np.abs(np.diff(theta) - dt * x["omega"]), kin, "rad", at="interval"),
        worst_check("kinematics.p_y", np.abs(np.diff(p_y) - dt * (x["p_dot_plus"] - x["p_dot_minus"])), kin, "m",
                    at="interval"),
        worst_check("kinematics.theta_nondecreasing", np.maximum(-np.diff(theta), 0.0), kin, "rad", at="interval",
                    detail="slipping law (4) needs theta non-decreasing (model.md 1.3)"),
    ]  # fmt: skip


def bound_checks(x: dict, prob: Problem, tol: dict[str, Tolerance]) -> list[Check]:
    """State polytope X, input polytope U, contact-force and rate bounds (model.md 2.3)."""
    b = tol["bounds"]
    boxes = {  # name: (lower, upper, unit, at)
        "theta": (0.0, math.pi / 2, "rad", "knot"),
        "p_y": (0.0, prob.geom.w_F, "m", "knot"),
        "f_nP": (0.0, prob.f_P_max, "N", "knot"),
        "f_tP": (-prob.f_P_max, prob.f_P_max, "N", "knot"),
        "f_nA": (0.0, prob.f_u, "N", "knot"),
        "f_nB": (0.0, prob.f_u, "N", "knot"),
        "omega": (0.0, prob.omega_max, "rad/s", "interval"),
        "p_dot_plus": (0.0, math.inf, "m/s", "interval"),
        "p_dot_minus": (0.0, math.inf, "m/s", "interval"),
    }
    return [
        worst_check(f"bounds.{name}", _outside(x[name], lo, hi), b, unit, at=at, detail=f"{lo:.6g} <= {name} <= {hi:.6g}")
        for name, (lo, hi, unit, at) in boxes.items()
    ]


def boundary_checks(x: dict, prob: Problem, tol: dict[str, Tolerance]) -> list[Check]:
    """Fixed states x_s = (theta_0, p_y,0) and theta_N = theta_goal (model.md 2.3)."""
    b, N = tol["boundary"], prob.N
    return [
        worst_check("boundary.theta_start", [abs(x["theta"][0] - prob.theta_start)], b, "rad", at="knot", index=[0]),
        worst_check("boundary.p_y_start", [abs(x["p_y"][0] - prob.p_y_start)], b, "m", at="knot", index=[0],
                    detail="p_y from the far face's bottom edge"),
        worst_check("boundary.theta_goal", [abs(x["theta"][N] - prob.theta_goal)], b, "rad", at="knot", index=[N]),
    ]  # fmt: skip


def consistency_checks(x: dict, prob: Problem, tol: dict[str, Tolerance]) -> list[Check]:
    """Recomputable fields: t_k = k dt (s) and world positions A, B, C, P = FK(theta, p_y) (m)."""
    c = tol["consistency"]
    world = mechanics.world_positions(prob.geom, x["theta"], x["p_y"])
    checks = [worst_check("consistency.time", np.abs(x["t"] - prob.dt * np.arange(prob.N + 1)), c, "s", at="knot")]
    for point in ("A", "B", "C", "P"):
        fk_x, fk_y = (np.broadcast_to(v, x["theta"].shape) for v in getattr(world, point))
        dev = np.maximum(np.abs(x[point][:, 0] - fk_x), np.abs(x[point][:, 1] - fk_y))
        checks.append(worst_check(f"consistency.world_{point}", dev, c, "m", at="knot", detail="world position = FK(theta, p_y)"))
    return checks


def residual_checks(plan: Plan, prob: Problem, tol: dict[str, Tolerance]) -> list[Check]:
    """Every residual check of the plan (see the functions above), in a fixed order."""
    x = _arrays(plan)
    families = (equilibrium_checks, finger_checks, kinematics_checks, bound_checks, boundary_checks, consistency_checks)
    return [check for family in families for check in family(x, prob, tol)]
