"""Forward kinematics and the finger force (model.md 1.2, 1.3, 1.5).

Every function here evaluates on floats, numpy arrays (elementwise over knots) and Pyomo
expressions: only ``sin``/``cos`` are dispatched (see ``_dispatch``), everything else is arithmetic.
Positions are **relative to B** (what eq. (1c), (6c), (7)-(12) consume), in metres.
"""

from __future__ import annotations

from typing import Any, NamedTuple

from ._dispatch import cos, sin
from .geometry import Geometry

__all__ = [
    "D",
    "Positions",
    "WorldPositions",
    "body_to_world",
    "finger_force",
    "finger_force_cs",
    "finger_moment",
    "fk",
    "fk_cs",
    "fk_world",
    "rotate",
    "world_positions",
]


class Positions(NamedTuple):
    """Contact and CoM positions relative to B, world axes (m), plus B's world x (model.md 1.3).

    A = upper near corner (on the wall), C = centre of mass, P = finger contact; B_Wx = w_wall sin(theta)
    is the world x of B (B_W = (B_Wx, 0)), used to draw and replay, not by the statics.
    """

    A_x: Any
    A_y: Any
    C_x: Any
    C_y: Any
    P_x: Any
    P_y: Any
    B_Wx: Any


class WorldPositions(NamedTuple):
    """World coordinates (x, y) in m of A, B, C, P; origin at the wall/floor corner (model.md 1.2)."""

    A: tuple[Any, Any]
    B: tuple[Any, Any]
    C: tuple[Any, Any]
    P: tuple[Any, Any]


def rotate(c: Any, s: Any, x: Any, y: Any) -> tuple[Any, Any]:
    """R(theta) (x, y) with R = [[c, -s], [s, c]] (model.md 1.3); c = cos(theta), s = sin(theta)."""
    return x * c - y * s, x * s + y * c


def fk(geom: Geometry, theta: Any, p_y: Any) -> Positions:
    """Forward kinematics FK(theta, p_y) relative to B (model.md 1.3, eq. 13b), metres.

    theta (rad): angle from x_W to x_B, counter-clockwise (0 flat, pi/2 standing).
    p_y (m): finger coordinate along the far face from its bottom edge, P = (L, y_F + p_y) in F_B.
    A = (-w s, w c), C = R (c_x, c_y), P = R (L, y_F + p_y), B_Wx = w s with w = w_wall.
    """
    return fk_cs(geom, cos(theta), sin(theta), p_y)


def fk_cs(geom: Geometry, c: Any, s: Any, p_y: Any) -> Positions:
    """`fk` from c = cos(theta), s = sin(theta): polynomial in (c, s, p_y), which keeps a compiled
    model's expressions (and their Hessians) small when c and s are decision variables."""
    A_x, A_y = rotate(c, s, 0.0, geom.w_wall)
    C_x, C_y = rotate(c, s, geom.c_x, geom.c_y)
    P_x, P_y = rotate(c, s, geom.L, geom.finger_height(p_y))
    return Positions(A_x, A_y, C_x, C_y, P_x, P_y, geom.w_wall * s)


def body_to_world(geom: Geometry, theta: Any, x_b: Any, y_b: Any) -> tuple[Any, Any]:
    """World position (m) of the body point (x_b, y_b): Q_W = B_W + R(theta) q (model.md 1.3)."""
    c, s = cos(theta), sin(theta)
    qx, qy = rotate(c, s, x_b, y_b)
    return geom.w_wall * s + qx, qy


def world_positions(geom: Geometry, theta: Any, p_y: Any) -> WorldPositions:
    """World coordinates (m) of A, B, C, P for drawing and replay (model.md 1.3: B_W = (w_wall s, 0))."""
    pos = fk(geom, theta, p_y)
    bx = pos.B_Wx
    return WorldPositions(
        A=(bx + pos.A_x, pos.A_y), B=(bx, 0.0 * bx), C=(bx + pos.C_x, pos.C_y), P=(bx + pos.P_x, pos.P_y)
    )


fk_world = world_positions


def finger_force(theta: Any, f_nP: Any, f_tP: Any) -> tuple[Any, Any]:
    """World components (f_x, f_y) in N of the finger force on the part (model.md 1.5).

    [f_x; f_y] = R(theta) [-f_nP; f_tP]: f_nP >= 0 presses along n_P = -x_B (toward the wall),
    f_tP acts along t_P = +y_B (the direction in which p_y grows).
    """
    return finger_force_cs(cos(theta), sin(theta), f_nP, f_tP)


def finger_force_cs(c: Any, s: Any, f_nP: Any, f_tP: Any) -> tuple[Any, Any]:
    """`finger_force` from c = cos(theta), s = sin(theta) (N)."""
    return rotate(c, s, -f_nP, f_tP)


def D(pos: Positions, mu_A: Any) -> Any:
    """Lever coefficient of f_nA in the moment balance about B, D = mu_A A_x - A_y (m).

    model.md 1.6: D = -w_wall (mu_A sin + cos) < 0 on [0, pi/2], so |D| = -D (N m per N of f_nA).
    """
    return mu_A * pos.A_x - pos.A_y


def finger_moment(pos: Positions, f_x: Any, f_y: Any) -> Any:
    """Moment of the finger force about B, M_P = P_x f_y - P_y f_x (N m, CCW positive; model.md 1.6)."""
    return pos.P_x * f_y - pos.P_y * f_x
