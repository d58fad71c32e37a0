"""The constraints of eq. (13) as one table (model.md 2.3), written once.

The compiler builds the Pyomo model from this table (`pivotspec.compile.trajectory`) and the
checker evaluates the same rows on a plan's numbers (`pivotspec.check.residuals`), so the two can
never drift apart. Each row is a function of `(v, prob, k)`: `v` gives the trajectory quantities by
name (`v.theta[k]`, `v.f_tA[k]`, ...), as Pyomo variables when compiling and as numpy arrays when
checking (then `k` is an index array and one call evaluates every knot at once); `mechanics`
evaluates on both. The checker's independence comes from the LP re-solves and closed forms, not
from a second hand-written copy of these rows.

Row senses: `==` (residual = 0), `>=` (slack >= 0), `perp` (complementarity: `expr >= 0`,
`right >= 0`, their product 0) and `defines` (a quantity the compiler eliminates: f_tA and f_tB
are substituted by the slipping law (4), and the checker holds the plan's stored values to it).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Literal

from pivotspec import mechanics
from pivotspec.mechanics._dispatch import cos, sin

from .problem import Problem

Expr = Callable[[Any, Problem, Any], Any]
Over = Literal["knot", "interval"]


@dataclass(frozen=True)
class Row:
    """One constraint family of eq. (13): `name` is also its check's name, `family` its tolerance's."""

    name: str
    eq: str  # where it comes from: the paper's equation or model.md section
    sense: Literal["==", ">=", "perp", "defines"]
    expr: Expr
    unit: str
    family: str
    right: Expr | None = None  # the second function of a `perp` row
    detail: str = ""
    checked: bool = True  # False: about quantities a plan does not store (cos and sin of theta)
    compiled: bool = True  # False: implied by other rows and bounds (checked only)


@dataclass(frozen=True)
class Group:
    """Rows built into one Pyomo component (`component`), indexed over `index(prob)` (and the row)."""

    component: str
    over: Over
    rows: tuple[Row, ...]
    index: Callable[[Problem], Sequence[int]]


def _knots(prob: Problem) -> range:
    return prob.knots


def _intervals(prob: Problem) -> range:
    return prob.intervals


def _unpaired(prob: Problem) -> list[int]:
    return [prob.unpaired_knot]


def _set(limit: float | None) -> float:
    """An execution limit in a row of its group: the group's index is empty where the spec leaves it out."""
    assert limit is not None
    return limit


def positions(v, prob: Problem, k) -> mechanics.Positions:
    """FK positions relative to B [m] at knot(s) k (model.md 1.3, eq. 13b), from cos and sin of theta."""
    return mechanics.fk_cs(prob.geom, v.cos_theta[k], v.sin_theta[k], v.p_y[k])


def finger_force(v, k) -> tuple[Any, Any]:
    """World finger force (f_x, f_y) [N] at knot(s) k (model.md 1.5)."""
    return mechanics.finger_force_cs(v.cos_theta[k], v.sin_theta[k], v.f_nP[k], v.f_tP[k])


def _balance(i: int) -> Expr:
    # eq. (1): forces x, y and the moment about B, with the frictions f_tA, f_tB of (4)
    def residual(v, prob, k):
        return mechanics.newton_euler_residuals(
            positions(v, prob, k), v.f_nA[k], v.f_tA[k], v.f_nB[k], v.f_tB[k], *finger_force(v, k), prob.mg
        )[i]

    return residual


def pairing_label(finger_pairing: str) -> str:
    """`task.finger_pairing` and which knot's finger forces interval k's slip rates complement
    (model.md 2.3): printed with every margins table, since the two give different margins at
    coarse dt (docs/pairing-convergence.md)."""
    return f"finger pairing {finger_pairing} (interval k with knot {'k+1' if finger_pairing == 'implicit' else 'k'})"


def pairing(prob: Problem) -> str:
    """`pairing_label` of a problem."""
    return pairing_label("implicit" if prob.implicit_pairing else "explicit")


def plan_pairing(spec: dict) -> str:
    """`pairing_label` of a plan's spec (a hand-written plan may leave the field to its default)."""
    from pivotspec.spec.models import Task

    return pairing_label(spec.get("task", {}).get("finger_pairing", Task.model_fields["finger_pairing"].default))


# the table of eq. (13) kept one row a line (the formatter would give each argument its own)
# fmt: off
EQ13: tuple[Group, ...] = (
    Group("cos_link", "knot", (Row("fk.cos", "(13b)", "==", lambda v, p, k: v.cos_theta[k] - cos(v.theta[k]), "-",
                                   "kinematics", checked=False),), _knots),
    Group("sin_link", "knot", (Row("fk.sin", "(13b)", "==", lambda v, p, k: v.sin_theta[k] - sin(v.theta[k]), "-",
                                   "kinematics", checked=False),), _knots),
    Group("equilibrium", "knot", (
        Row("equilibrium.force_x", "(1a)", "==", _balance(0), "N", "equilibrium", detail="eq. (1a): f_nA + f_tB + f_x"),
        Row("equilibrium.force_y", "(1b)", "==", _balance(1), "N", "equilibrium",
            detail="eq. (1b): f_tA + f_nB + mg + f_y"),
        Row("equilibrium.moment_B", "(1c)", "==", _balance(2), "N m", "equilibrium",
            detail="eq. (1c): moments about B"),
    ), _knots),
    Group("slip", "knot", (
        Row("slip.A", "(4)", "defines", lambda v, p, k: v.f_tA[k] - p.mu_A * v.f_nA[k], "N", "slip",
            detail="eq. (4): f_tA - mu_A f_nA"),
        Row("slip.B", "(4)", "defines", lambda v, p, k: v.f_tB[k] + p.mu_B * v.f_nB[k], "N", "slip",
            detail="eq. (4): f_tB + mu_B f_nB"),
    ), _knots),
    Group("theta_step", "interval", (
        Row("kinematics.theta", "model.md 2.3", "==", lambda v, p, k: v.theta[k + 1] - (v.theta[k] + p.dt * v.omega[k]),
            "rad", "kinematics", detail="theta_k+1 = theta_k + dt omega_k"),
    ), _intervals),
    Group("p_y_step", "interval", (
        Row("kinematics.p_y", "model.md 2.3", "==",
            lambda v, p, k: v.p_y[k + 1] - (v.p_y[k] + p.dt * (v.p_dot_plus[k] - v.p_dot_minus[k])), "m", "kinematics",
            detail="p_y,k+1 = p_y,k + dt (p_dot+ - p_dot-)"),
    ), _intervals),
    Group("theta_order", "interval", (
        Row("kinematics.theta_nondecreasing", "(4), model.md 1.3", ">=", lambda v, p, k: v.theta[k + 1] - v.theta[k],
            "rad", "kinematics", detail="slipping law (4) needs theta non-decreasing (model.md 1.3)", compiled=False),
    ), _intervals),
    # eq. (5): sliding toward +t_P forces f_tP = +mu_P f_nP and vice versa; cone at the unpaired knot.
    # With a finger margin m_P the law is planned with (1 - m_P) mu_P (mu_P_plan, docs/execution.md E1)
    Group("finger_plus", "interval", (
        Row("finger.complementarity_plus", "(5)", "perp", lambda v, p, k: v.p_dot_plus[k], "m/s | N", "complementarity",
            right=lambda v, p, k: p.mu_P_plan * v.f_nP[p.paired_knot(k)] - v.f_tP[p.paired_knot(k)],
            detail="|min(p_dot+, mu_P f_nP - f_tP)|"),
    ), _intervals),
    Group("finger_minus", "interval", (
        Row("finger.complementarity_minus", "(5)", "perp",
            lambda v, p, k: v.p_dot_minus[k], "m/s | N", "complementarity",
            right=lambda v, p, k: p.mu_P_plan * v.f_nP[p.paired_knot(k)] + v.f_tP[p.paired_knot(k)],
            detail="|min(p_dot-, mu_P f_nP + f_tP)|"),
    ), _intervals),
    Group("cone", "knot", (
        Row("finger.cone_plus", "(5)", ">=", lambda v, p, k: p.mu_P_plan * v.f_nP[k] - v.f_tP[k], "N", "cone",
            detail="f_tP <= mu_P f_nP at the unpaired knot"),
        Row("finger.cone_minus", "(5)", ">=", lambda v, p, k: p.mu_P_plan * v.f_nP[k] + v.f_tP[k], "N", "cone",
            detail="-f_tP <= mu_P f_nP at the unpaired knot"),
    ), _unpaired),
    # execution limits (docs/execution.md E4, E5); no rows when the spec sets no limit
    Group("force_rate", "interval", (
        Row("limits.force_rate_f_nP", "E4", ">=",
            lambda v, p, k: p.dt * _set(p.force_rate_max) - (v.f_nP[k + 1] - v.f_nP[k]),
            "N", "execution", detail="f_nP,k+1 - f_nP,k <= dt force_rate_max"),
        Row("limits.force_rate_f_nP_down", "E4", ">=",
            lambda v, p, k: p.dt * _set(p.force_rate_max) + (v.f_nP[k + 1] - v.f_nP[k]),
            "N", "execution", detail="f_nP,k - f_nP,k+1 <= dt force_rate_max"),
        Row("limits.force_rate_f_tP", "E4", ">=",
            lambda v, p, k: p.dt * _set(p.force_rate_max) - (v.f_tP[k + 1] - v.f_tP[k]),
            "N", "execution", detail="f_tP,k+1 - f_tP,k <= dt force_rate_max"),
        Row("limits.force_rate_f_tP_down", "E4", ">=",
            lambda v, p, k: p.dt * _set(p.force_rate_max) + (v.f_tP[k + 1] - v.f_tP[k]),
            "N", "execution", detail="f_tP,k - f_tP,k+1 <= dt force_rate_max"),
    ), lambda p: p.intervals if p.force_rate_max is not None else ()),
    Group("omega_rate", "interval", (
        Row("limits.omega_rate", "E5", ">=",
            lambda v, p, k: p.dt * _set(p.omega_rate_max) - (v.omega[k + 1] - v.omega[k]),
            "rad/s", "execution", detail="omega_k+1 - omega_k <= dt omega_rate_max"),
        Row("limits.omega_rate_down", "E5", ">=",
            lambda v, p, k: p.dt * _set(p.omega_rate_max) + (v.omega[k + 1] - v.omega[k]),
            "rad/s", "execution", detail="omega_k - omega_k+1 <= dt omega_rate_max"),
    ), lambda p: range(p.N - 1) if p.omega_rate_max is not None else ()),
)
# fmt: on


@dataclass(frozen=True)
class Bound:
    """Bounds lo <= var <= hi of one trajectory variable (model.md 2.3: X, U, contact forces, rates)."""

    var: str
    lo: float
    hi: float
    unit: str
    over: Over
    doc: str
    checked: bool = True


def bounds(prob: Problem) -> tuple[Bound, ...]:
    """Every trajectory variable's bounds, in the compiled model's declaration order; the execution
    limits d (edge distance, E2) and the slide rate (E3) tighten those of p_y and p_dot."""
    inf = math.inf
    d = prob.edge_distance or 0.0
    slide = inf if prob.slide_rate_max is None else prob.slide_rate_max
    return (
        Bound("theta", 0.0, math.pi / 2, "rad", "knot", "angle of the part from flat [rad]"),  # state polytope X
        Bound("cos_theta", 0.0, 1.0, "-", "knot", "cos(theta) [-]", checked=False),
        Bound("sin_theta", 0.0, 1.0, "-", "knot", "sin(theta) [-]", checked=False),
        Bound("p_y", d, prob.geom.w_F - d, "m", "knot", "finger position from the far face's bottom edge [m]"),
        Bound("f_nP", 0.0, prob.f_P_max, "N", "knot", "finger normal force [N]"),  # input polytope U
        Bound("f_tP", -prob.f_P_max, prob.f_P_max, "N", "knot", "finger tangential force [N]"),
        Bound("f_nA", 0.0, prob.f_u, "N", "knot", "wall normal force at A [N]"),
        Bound("f_nB", 0.0, prob.f_u, "N", "knot", "floor normal force at B [N]"),
        Bound("omega", 0.0, prob.omega_max, "rad/s", "interval", "rotation rate [rad/s]; >= 0 by (4)"),
        Bound("p_dot_plus", 0.0, slide, "m/s", "interval", "finger slip rate toward +t_P [m/s]"),
        Bound("p_dot_minus", 0.0, slide, "m/s", "interval", "finger slip rate toward -t_P [m/s]"),
    )


@dataclass(frozen=True)
class Fixed:
    """A boundary state var[knot] = value (model.md 2.3: x_s and theta_N); `name` is its check's."""

    name: str
    var: str
    knot: int
    value: float
    unit: str
    detail: str = ""


def boundary(prob: Problem) -> tuple[Fixed, ...]:
    """x_s = (theta_0, p_y,0) and theta_N = theta_goal; p_y,N is free (model.md 2.3)."""
    return (
        Fixed("boundary.theta_start", "theta", 0, prob.theta_start, "rad"),
        Fixed("boundary.p_y_start", "p_y", 0, prob.p_y_start, "m", "p_y from the far face's bottom edge"),
        Fixed("boundary.theta_goal", "theta", prob.N, prob.theta_goal, "rad"),
    )
