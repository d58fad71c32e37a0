"""The plan as a function of the measured angle theta (replay-notes: schedule by angle, not clock).

A plan's theta is non-decreasing (omega >= 0), so theta -> knot index is a monotone map; on a
plateau (knots at one angle) the schedule moves on to the plateau's last knot, so a plan that
slides the finger before turning asks for the slid position as soon as the part moves.

A re-plan of the MPC controller (mpc.py) is followed from its start knot on: `PlanSchedule(plan,
prob, first=k)` holds knots k..N only, in the plan's own numbering and on its own timeline.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from pivotspec import mechanics
from pivotspec.model import Plan, Problem

COLUMNS = ("p_y", "f_nP", "f_tP", "f_nA", "f_nB")


@dataclass(frozen=True)
class PlanPoint:
    """The plan at one (fractional) knot s: forces [N] on the part, world positions [m] (x, y)."""

    s: float
    theta: float
    p_y: float
    f_nP: float
    f_tP: float
    f_nA: float
    f_nB: float
    f_P: tuple[float, float]  # finger force on the part, world (x, y) [N]
    P: tuple[float, float]  # contact point, world [m]
    p_y_span: tuple[float, float]  # (lowest, highest) p_y [m] the plan has at this angle: a slide's span on a plateau


class PlanSchedule:
    """Interpolates a plan's knots `first`..N (default: all) at a measured angle."""

    def __init__(self, plan: Plan, prob: Problem, first: int = 0):
        self.plan = plan
        self.prob = prob
        k = plan.knots
        self.first = first
        self.theta = np.maximum.accumulate(np.asarray(k.theta[first:], dtype=float))
        n = len(self.theta)
        # strictly increasing abscissa: plateaus are ordered by knot, and np.interp's "right" value at
        # a tie picks the plateau's last knot
        self._x = self.theta + np.arange(n) * 1e-9
        self._index = np.arange(first, first + n, dtype=float)
        # one row per knot, interpolated as a whole (this runs every simulation step)
        self._table = np.column_stack(
            [self.theta] + [np.asarray(getattr(k, name)[first:], dtype=float) for name in COLUMNS]
        )
        self.times = np.asarray(k.t[first:], dtype=float)
        self.duration = float(self.times[-1])

    @property
    def theta_goal(self) -> float:
        return float(self.theta[-1])

    def knot_at(self, theta: float) -> float:
        """Fractional knot index reached at angle theta [rad] (clipped to first..N)."""
        x = self._x
        if theta >= x[-1]:
            return float(self._index[-1])
        # the last knot whose angle is <= theta, then linear within the next interval
        i = int(np.searchsorted(x, theta + 1e-9 * len(x), side="right")) - 1
        i = max(i, 0)
        if i >= len(x) - 1:
            return float(self.first + i)
        frac = (theta - self.theta[i]) / max(self.theta[i + 1] - self.theta[i], 1e-12)
        return float(self.first + i + min(max(frac, 0.0), 1.0))

    def at_knot(self, s: float) -> PlanPoint:
        """The plan at fractional knot s (first..N): linear interpolation between its two knots."""
        last = len(self._table) - 1
        s = min(max(s, float(self.first)), float(self.first + last))
        i = min(int(s) - self.first, last - 1)
        row = self._table[i] + (s - self.first - i) * (self._table[i + 1] - self._table[i])
        theta, *values = (float(x) for x in row)
        v = dict(zip(COLUMNS, values))
        f_x, f_y = mechanics.finger_force(theta, v["f_nP"], v["f_tP"])
        g = self.prob.geom
        P = mechanics.body_to_world(g, theta, g.L, g.y_F + v["p_y"])
        return PlanPoint(
            s=s,
            theta=theta,
            f_P=(float(f_x), float(f_y)),
            P=(float(P[0]), float(P[1])),
            p_y_span=(v["p_y"], v["p_y"]),
            **v,
        )

    def at(self, theta: float) -> PlanPoint:
        """The plan at a measured angle theta [rad], with the span of p_y it has at that angle."""
        return replace(self.at_knot(self.knot_at(theta)), p_y_span=self.p_y_range(theta))

    def knot_at_time(self, t: float) -> float:
        """Fractional knot index of the plan's own timeline at clock time t [s] (clipped to 0..N)."""
        return float(np.interp(t, self.times, self._index))

    def first_knot_at(self, theta: float) -> float:
        """Fractional knot index where the plan first reaches angle theta [rad]: a plateau's first knot
        (`_x` puts it leftmost), where `knot_at` gives its last."""
        return float(np.interp(theta, self._x, self._index))

    def p_y_range(self, theta: float) -> tuple[float, float]:
        """(lowest, highest) p_y [m] the plan has at angle theta [rad]: one value on a turning
        interval, the span of a slide where the plan holds theta (a plateau of knots)."""
        first, last = self.first_knot_at(theta), self.knot_at(theta)
        p_y = self._table[:, 1 + COLUMNS.index("p_y")]
        rows = p_y[math.ceil(first) - self.first : math.floor(last) - self.first + 1]
        values = np.concatenate([np.interp([first, last], self._index, p_y), rows])
        return float(values.min()), float(values.max())

    def time_window(self, theta: float) -> tuple[float, float]:
        """(earliest, latest) time [s] at which the plan is at angle theta [rad]: equal on a turning
        interval, a plateau's first and last knot times where the plan holds theta while it slides."""
        early, late = np.interp([self.first_knot_at(theta), self.knot_at(theta)], self._index, self.times)
        return float(min(early, late)), float(late)
