"""The state of a trajectory at its margin knots K: what every margin and lower level is evaluated on.

The plan's closed-form margins (`closed_form_margins`), the checker's LP re-solves and joint box
(check/margins.py, check/joint.py), the report's contact bounds (report/runfigures.py) and the
joint box's start point (compile/joint.py) all read the same state, built here once.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from pivotspec import mechanics

from .problem import Problem


class MarginState(NamedTuple):
    """A trajectory at each knot k of K (arrays in the order of `K`, SI units)."""

    K: list[int]  # the margin knots (model.md 3.3)
    theta: np.ndarray  # the part's angle [rad]
    p_y: np.ndarray  # finger position from the far face's bottom edge [m]
    f_nP: np.ndarray  # finger normal force [N]
    f_tP: np.ndarray  # finger tangential force [N]
    pos: mechanics.Positions  # A, C, P relative to B and B's world x, by FK(theta, p_y) [m]
    f_x: np.ndarray  # world x of the finger force on the part [N]
    f_y: np.ndarray  # world y of the finger force on the part [N]


def margin_state(prob: Problem, theta: Sequence[float], p_y: Sequence[float], f_nP: Sequence[float],
                 f_tP: Sequence[float]) -> MarginState:  # fmt: skip
    """The state at the margin knots K of trajectory arrays over every knot 0..N: the angles,
    positions and finger forces taken at K, the positions by FK and the finger force in world axes."""
    K = list(prob.margin_knots)
    th, py, fn, ft = (np.asarray(v, dtype=float)[K] for v in (theta, p_y, f_nP, f_tP))
    f_x, f_y = mechanics.finger_force(th, fn, ft)
    return MarginState(K, th, py, fn, ft, mechanics.fk(prob.geom, th, py), f_x, f_y)
