"""Static equilibrium of the pivoting part (model.md 2.3, paper eqs. (1), (4)).

Contact forces: at A (on the wall) the normal f_nA acts along +x_W, friction f_tA along y_W; at B
(on the floor) the normal f_nB along +y_W, friction f_tB along x_W.  Both contacts slip (eq. (4)):
f_tA = +mu_A f_nA (A slides down, friction up), f_tB = -mu_B f_nB (B slides away from the wall,
friction toward it).  mg is the *signed* weight, mg = m g with g = -9.81 m/s^2 (mg < 0).

The residual functions evaluate on floats, numpy arrays and Pyomo expressions.  The interval /
solve helpers (``static_force_interval``, ``static_force_family``) are floats only.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from .geometry import Geometry
from .kinematics import D, Positions, finger_force, finger_moment, fk

__all__ = [
    "EquilibriumResiduals",
    "ExplicitEquilibriumResiduals",
    "equilibrium_residuals",
    "equilibrium_residuals_explicit",
    "equilibrium_residuals_pos",
    "h_min",
    "newton_euler_residuals",
    "slip_residuals",
    "static_force_family",
    "static_force_interval",
    "static_forces_at",
]


class EquilibriumResiduals(NamedTuple):
    """Residuals of eq. (1): net force x (N), net force y (N), net moment about B (N m)."""

    force_x: Any
    force_y: Any
    moment_B: Any


class ExplicitEquilibriumResiduals(NamedTuple):
    """Eq. (1) residuals (N, N, N m) plus the slipping equalities of eq. (4) (N)."""

    force_x: Any
    force_y: Any
    moment_B: Any
    slip_A: Any
    slip_B: Any


def newton_euler_residuals(
    pos: Positions, f_nA: Any, f_tA: Any, f_nB: Any, f_tB: Any, f_x: Any, f_y: Any, mg: Any
) -> EquilibriumResiduals:
    """Static balance of the part, eq. (1a)-(1c) (model.md 1.6 item 1), before substituting (4).

    Net force x (N), net force y (N) and net CCW moment about B (N m) of: (f_nA, f_tA) at A,
    (f_tB, f_nB) at B, the weight (0, mg) at C and the finger force (f_x, f_y) at P.  Zero at an
    equilibrium.
    """
    # (1a), (1b): sum of forces; (1c): moments about B, tau = Q_x F_y - Q_y F_x (model.md 1.2)
    r_x = f_nA + f_tB + f_x
    r_y = f_tA + f_nB + mg + f_y
    r_m = pos.A_x * f_tA - pos.A_y * f_nA + pos.C_x * mg + finger_moment(pos, f_x, f_y)
    return EquilibriumResiduals(r_x, r_y, r_m)


def slip_residuals(f_nA: Any, f_tA: Any, f_nB: Any, f_tB: Any, mu_A: Any, mu_B: Any) -> tuple[Any, Any]:
    """Slipping equalities eq. (4) as residuals (N): f_tA - mu_A f_nA, f_tB + mu_B f_nB (model.md 1.6 item 2)."""
    return f_tA - mu_A * f_nA, f_tB + mu_B * f_nB


def equilibrium_residuals_pos(
    pos: Positions, f_nA: Any, f_nB: Any, f_x: Any, f_y: Any, mu_A: Any, mu_B: Any, mg: Any
) -> EquilibriumResiduals:
    """Eq. (1) with the slipping law (4) substituted, from positions and world finger force (model.md 2.3).

        f_nA - mu_B f_nB + f_x = 0
        mu_A f_nA + f_nB + mg + f_y = 0
        D f_nA + C_x mg + P_x f_y - P_y f_x = 0          (D = mu_A A_x - A_y)

    Returns (N, N, N m).  Use this form when the FK positions are separate decision variables (13b).
    """
    return newton_euler_residuals(pos, f_nA, mu_A * f_nA, f_nB, -mu_B * f_nB, f_x, f_y, mg)


def equilibrium_residuals(
    geom: Geometry, theta: Any, p_y: Any, f_nA: Any, f_nB: Any, f_nP: Any, f_tP: Any, mu_A: Any, mu_B: Any, mg: Any
) -> EquilibriumResiduals:
    """The three equilibrium residuals of eq. (1) with (4) substituted, at state (theta, p_y) (model.md 2.3).

    theta in rad, p_y in m, forces in N, mg signed (N, < 0).  Returns (force_x N, force_y N, moment_B N m).
    """
    f_x, f_y = finger_force(theta, f_nP, f_tP)
    return equilibrium_residuals_pos(fk(geom, theta, p_y), f_nA, f_nB, f_x, f_y, mu_A, mu_B, mg)


def equilibrium_residuals_explicit(
    geom: Geometry,
    theta: Any,
    p_y: Any,
    f_nA: Any,
    f_tA: Any,
    f_nB: Any,
    f_tB: Any,
    f_nP: Any,
    f_tP: Any,
    mu_A: Any,
    mu_B: Any,
    mg: Any,
) -> ExplicitEquilibriumResiduals:
    """Eq. (1) with f_tA, f_tB explicit, plus eq. (4) as two separate residuals (for checking plans).

    Returns (force_x N, force_y N, moment_B N m, slip_A N, slip_B N).
    """
    f_x, f_y = finger_force(theta, f_nP, f_tP)
    ne = newton_euler_residuals(fk(geom, theta, p_y), f_nA, f_tA, f_nB, f_tB, f_x, f_y, mg)
    return ExplicitEquilibriumResiduals(*ne, *slip_residuals(f_nA, f_tA, f_nB, f_tB, mu_A, mu_B))


def static_forces_at(
    geom: Geometry, theta: Any, p_y: Any, f_nB: Any, mu_A: Any, mu_B: Any, mg: Any
) -> tuple[Any, Any, Any]:
    """The unique (f_nA, f_nP, f_tP) in N that, with the given f_nB (N), satisfy eq. (1)+(4).

    Floats or numpy arrays.  Derivation (model.md 2.3): (1a), (1b) give f_x = mu_B f_nB - f_nA and
    f_y = -mg - f_nB - mu_A f_nA; in (1c)
        f_nA = [(P_x - C_x) mg + (P_x + mu_B P_y) f_nB] / (D - mu_A P_x + P_y),
    and [f_nP; f_tP] = [-(c f_x + s f_y); -s f_x + c f_y] inverts model.md 1.5.  The denominator is
    the 3x3 minor of the system without the f_nB column; where it vanishes f_nB is not free (nan).
    Signs (f_nA >= 0, cone, bounds) are *not* checked: see ``static_force_interval``.
    """
    pos = fk(geom, theta, p_y)
    den = D(pos, mu_A) - mu_A * pos.P_x + pos.P_y
    num = (pos.P_x - pos.C_x) * mg + (pos.P_x + mu_B * pos.P_y) * f_nB
    f_nA: np.ndarray | float  # an array where the state or f_nB is one
    with np.errstate(divide="ignore", invalid="ignore"):
        if isinstance(den, np.ndarray) or isinstance(num, np.ndarray):
            f_nA = np.where(den != 0, num / np.where(den != 0, den, 1.0), np.nan)
        else:
            f_nA = num / den if den != 0 else math.nan
    f_x = mu_B * f_nB - f_nA
    f_y = -mg - f_nB - mu_A * f_nA
    c, s = np.cos(theta), np.sin(theta)
    f_nP = -(c * f_x + s * f_y)
    f_tP = -s * f_x + c * f_y
    if np.ndim(f_nA) == 0:
        return float(f_nA), float(f_nP), float(f_tP)
    return f_nA, f_nP, f_tP


def static_force_family(
    geom: Geometry, theta: float, p_y: float, mu_A: float, mu_B: float, mg: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Linear data of the equilibrium set in z = (f_nA, f_nB, f_nP, f_tP) (N): M z = r, M is 3x4.

    Built by evaluating ``equilibrium_residuals`` (affine in z) at z = 0 and the unit vectors, so the
    physics is not restated.  Returns (M, r, null) with ``null`` an orthonormal basis (4 x k) of
    ker M (k = 1 except on a measure-zero set of states, model.md 2.3).
    """

    def res(z):
        f_nA, f_nB, f_nP, f_tP = z
        return np.array(
            equilibrium_residuals(geom, float(theta), float(p_y), f_nA, f_nB, f_nP, f_tP, mu_A, mu_B, mg), dtype=float
        )

    r0 = res(np.zeros(4))
    M = np.column_stack([res(e) - r0 for e in np.eye(4)])
    _, sv, vt = np.linalg.svd(M)
    scale = max(sv[0], 1e-300)
    rank = int(np.sum(sv > 1e-12 * scale))
    return M, -r0, vt[rank:].T


def _force_bounds(mu_P: float, f_u: float, f_P_max: float) -> tuple[np.ndarray, np.ndarray]:
    """Rows G z <= h of the bounds and finger cone in z = (f_nA, f_nB, f_nP, f_tP) (model.md 2.3)."""
    G = np.array(
        [
            [-1, 0, 0, 0],
            [1, 0, 0, 0],  # 0 <= f_nA <= f_u
            [0, -1, 0, 0],
            [0, 1, 0, 0],  # 0 <= f_nB <= f_u
            [0, 0, -1, 0],
            [0, 0, 1, 0],  # 0 <= f_nP <= f_P_max
            [0, 0, 0, 1],
            [0, 0, 0, -1],  # |f_tP| <= f_P_max
            [0, 0, -mu_P, 1],
            [0, 0, -mu_P, -1],  # |f_tP| <= mu_P f_nP (finger cone, eq. 5)
        ],
        dtype=float,
    )
    h = np.array([0, f_u, 0, f_u, 0, f_P_max, f_P_max, f_P_max, 0, 0], dtype=float)
    return G, h


def _interval_linprog(M, r, G, h):
    from scipy.optimize import linprog

    out = []
    for sign in (1.0, -1.0):
        res = linprog(
            np.array([0, sign, 0, 0]), A_ub=G, b_ub=h, A_eq=M, b_eq=r, bounds=[(None, None)] * 4, method="highs"
        )
        if res.status != 0 or res.x is None:  # status 0: solved, with a point
            return None
        out.append(res.x[1])
    return float(out[0]), float(out[1])


def static_force_interval(
    geom: Geometry,
    theta: float,
    p_y: float,
    mu_A: float,
    mu_B: float,
    mu_P: float,
    mg: float,
    f_u: float | None = None,
    f_P_max: float | None = None,
) -> tuple[float, float] | None:
    """Exact range [f_nB,min, f_nB,max] (N) of the floor normal force over all static equilibria.

    At the state (theta rad, p_y m) the three equations (1)+(4) in z = (f_nA, f_nB, f_nP, f_tP) leave
    a line z = z0 + t n; it is intersected with 0 <= f_nA, f_nB <= f_u, 0 <= f_nP <= f_P_max,
    |f_tP| <= f_P_max and the finger cone |f_tP| <= mu_P f_nP (model.md 2.3).  Returns None when no
    equilibrium exists.  Defaults f_u = f_P_max = 10 |mg|.  Floats only.
    """
    f_u = 10 * abs(mg) if f_u is None else float(f_u)
    f_P_max = 10 * abs(mg) if f_P_max is None else float(f_P_max)
    M, r, null = static_force_family(geom, theta, p_y, mu_A, mu_B, mg)
    G, h = _force_bounds(mu_P, f_u, f_P_max)
    if null.shape[1] != 1:  # rank-deficient system (a single point P, model.md 2.3): solve the LP
        return _interval_linprog(M, r, G, h)
    z0 = np.linalg.lstsq(M, r, rcond=None)[0]
    n = null[:, 0]
    gn = G @ n
    slack = h - G @ z0
    tol = 1e-12 * max(f_u, f_P_max, abs(mg), 1.0)
    t_lo, t_hi = -math.inf, math.inf
    for a, b in zip(gn, slack):
        if abs(a) <= 1e-14:
            if b < -tol:
                return None
        elif a > 0:
            t_hi = min(t_hi, b / a)
        else:
            t_lo = max(t_lo, b / a)
    if t_lo > t_hi + tol / max(np.max(np.abs(gn)), 1e-300):
        return None
    if t_lo > t_hi:  # touching within tolerance: a single equilibrium
        t_lo = t_hi = 0.5 * (t_lo + t_hi)
    ends = (z0[1] + t_lo * n[1], z0[1] + t_hi * n[1])
    lo, hi = min(ends), max(ends)
    return float(min(max(lo, 0.0), f_u)), float(min(max(hi, 0.0), f_u))


def h_min(geom: Geometry, mu_A: float, mu_P: float) -> float:
    """Lowest finger height h0 (m, body y of P from B) with a static equilibrium at theta = 0.

    model.md 2.3: h0 >= w_wall + mu_A L - (mu_A + mu_P)(L - c_x).  Exact under the conditions
    listed there (all Table I objects); ``static_force_interval`` at theta = 0 is the robust check.
    """
    return geom.w_wall + mu_A * geom.L - (mu_A + mu_P) * (geom.L - geom.c_x)
