"""Residual checks of a plan against the constraints of eq. (13) (model.md 2.3).

The rows, bounds and boundary states are those of `pivotspec.model.constraints`, the table the
compiler builds the model from, evaluated on the plan's own numbers: static equilibrium (1) with
the plan's stored frictions, slipping (4), the finger law (5) with the spec's pairing, the
kinematics between knots, bounds, boundary states; plus the consistency of recomputable fields.
"""

from __future__ import annotations

import numpy as np

from pivotspec import mechanics
from pivotspec.model import Check, Plan, Problem
from pivotspec.model import constraints as eq13

from .tolerances import Tolerance
from .worst import worst_check


def plan_arrays(plan: Plan) -> dict[str, np.ndarray]:
    """Every knot and interval field of the plan as a float array."""
    groups = (plan.knots, plan.intervals)
    return {name: np.asarray(getattr(g, name), dtype=float) for g in groups for name in type(g).model_fields}


def _outside(x: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Distance of each value outside [lo, hi] (0 inside)."""
    return np.maximum(np.maximum(lo - x, x - hi), 0.0)


class PlanVars:
    """A plan's trajectory as the constraint table reads it: arrays by name, cos and sin of theta
    recomputed (a plan stores theta only)."""

    def __init__(self, x: dict[str, np.ndarray]):
        self.__dict__.update(x, cos_theta=np.cos(x["theta"]), sin_theta=np.sin(x["theta"]))


def _violation(row: eq13.Row, v: PlanVars, prob: Problem, k: np.ndarray) -> np.ndarray:
    """Non-negative violation of one row at the indices k (|residual|, slack deficit, |min(a, b)|)."""
    value = np.asarray(row.expr(v, prob, k), dtype=float)
    if row.sense in ("==", "defines"):
        return np.abs(value)
    if row.sense == ">=":
        return np.maximum(-value, 0.0)
    assert row.right is not None  # the rows left are `perp` rows, which have a second function
    return np.abs(np.minimum(value, np.asarray(row.right(v, prob, k), dtype=float)))


def table_checks(x: dict, prob: Problem, tol: dict[str, Tolerance]) -> list[Check]:
    """Every checked row of the eq. (13) table (`pivotspec.model.constraints`), evaluated on the plan."""
    v, checks = PlanVars(x), []
    pairing = eq13.pairing(prob)
    for group in eq13.EQ13:
        k = np.asarray(list(group.index(prob)), dtype=int)
        if k.size == 0:  # e.g. an execution limit the spec does not set
            continue
        for row in group.rows:
            if row.checked:
                detail = f"{row.detail}, {pairing}" if row.sense == "perp" else row.detail
                checks.append(
                    worst_check(
                        row.name,
                        _violation(row, v, prob, k),
                        tol[row.family],
                        row.unit,
                        at=group.over,
                        index=k,
                        detail=detail,
                    )
                )
    return checks


def bound_checks(x: dict, prob: Problem, tol: dict[str, Tolerance]) -> list[Check]:
    """State polytope X, input polytope U, contact-force and rate bounds (model.md 2.3)."""
    return [
        worst_check(f"bounds.{b.var}", _outside(x[b.var], b.lo, b.hi), tol["bounds"], b.unit, at=b.over,
                    detail=f"{b.lo:.6g} <= {b.var} <= {b.hi:.6g}")
        for b in eq13.bounds(prob) if b.checked
    ]  # fmt: skip


def boundary_checks(x: dict, prob: Problem, tol: dict[str, Tolerance]) -> list[Check]:
    """Fixed states x_s = (theta_0, p_y,0) and theta_N = theta_goal (model.md 2.3)."""
    return [
        worst_check(
            f.name,
            [abs(x[f.var][f.knot] - f.value)],
            tol["boundary"],
            f.unit,
            at="knot",
            index=[f.knot],
            detail=f.detail,
        )
        for f in eq13.boundary(prob)
    ]


def consistency_checks(x: dict, prob: Problem, tol: dict[str, Tolerance]) -> list[Check]:
    """Recomputable fields: t_k = k dt (s) and world positions A, B, C, P = FK(theta, p_y) (m)."""
    c = tol["consistency"]
    world = mechanics.world_positions(prob.geom, x["theta"], x["p_y"])
    checks = [worst_check("consistency.time", np.abs(x["t"] - prob.dt * np.arange(prob.N + 1)), c, "s", at="knot")]
    for point in ("A", "B", "C", "P"):
        fk_x, fk_y = (np.broadcast_to(v, x["theta"].shape) for v in getattr(world, point))
        dev = np.maximum(np.abs(x[point][:, 0] - fk_x), np.abs(x[point][:, 1] - fk_y))
        checks.append(
            worst_check(f"consistency.world_{point}", dev, c, "m", at="knot", detail="world position = FK(theta, p_y)")
        )
    return checks


def residual_checks(plan: Plan, prob: Problem, tol: dict[str, Tolerance]) -> list[Check]:
    """Every residual check of the plan (see the functions above), in a fixed order."""
    x = plan_arrays(plan)
    families = (table_checks, bound_checks, boundary_checks, consistency_checks)
    return [check for family in families for check in family(x, prob, tol)]
