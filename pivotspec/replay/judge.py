"""The judge: did the replay pivot the part, and if not, why and when (docs/replay.md).

Success: theta reaches goal - tolerance while the wall, floor and finger contacts are kept. A
contact counts as lost only after `min_loss` s of absence (contact forces chatter). Failures, each
with the time and angle: wall_lost, floor_lost, finger_lost, finger_off_face (the contact left the
far face), finger_slipped (p_y ran ahead of the plan's), fell_back (theta dropped below its
maximum), tumbled (pivot axis tilted, or turned past the goal), stalled (no progress), timeout.
A finger_lost followed by fell_back within `dropped_window` is reported as `dropped`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pivotspec.mechanics import Geometry

from .profiles import Judge as JudgeCfg
from .scene import ContactSum, PartState
from .schedule import PlanPoint

CONTACTS = ("wall", "floor", "finger")


@dataclass
class Event:
    """One judged event: what happened, at which simulated time [s] and angle [deg]."""

    kind: str
    t: float
    theta_deg: float
    detail: str = ""

    def as_dict(self) -> dict:
        return {"kind": self.kind, "t": round(self.t, 4), "theta_deg": round(self.theta_deg, 3), "detail": self.detail}


@dataclass
class Tracking:
    """Running sums of measured-minus-planned errors (force on the part, N; finger position, m)."""

    n: int = 0
    sq: dict = field(default_factory=lambda: {k: 0.0 for k in ("finger", "wall", "floor", "planned_finger", "p_y")})
    peak: dict = field(default_factory=lambda: {k: 0.0 for k in ("finger", "wall", "floor", "p_y")})

    def add(self, name: str, err: float) -> None:
        self.sq[name] += err * err
        if name in self.peak:
            self.peak[name] = max(self.peak[name], abs(err))

    def rms(self, name: str) -> float:
        return math.sqrt(self.sq[name] / self.n) if self.n else float("nan")


class ReplayJudge:
    """Fed every step with the measured state; `done` once the verdict is settled."""

    def __init__(self, cfg: JudgeCfg, geom: Geometry, theta_goal: float, t_max: float, dt: float):
        self.cfg, self.geom, self.dt = cfg, geom, dt
        self.goal = theta_goal - math.radians(cfg.goal_tolerance_deg)
        self.theta_goal, self.t_max = theta_goal, t_max
        self.last_seen = {c: 0.0 for c in CONTACTS}
        self.bad_since: dict[str, float] = {}
        self.events: list[Event] = []
        self.failure: Event | None = None
        self.success_t: float | None = None
        self.theta_max = 0.0
        self.progress = (0.0, 0.0)  # (time, theta_max) of the last progress
        self.filtered = {c: np.zeros(2) for c in CONTACTS}
        self.alpha = 1.0 - math.exp(-dt / cfg.filter_tau)
        self.tracking = Tracking()
        self.stop_t: float | None = None
        self.t = 0.0

    @property
    def done(self) -> bool:
        """The verdict is settled: goal reached, or `dropped_window` s after the first failure."""
        return self.stop_t is not None and self.t >= self.stop_t

    def _event(self, kind: str, t: float, theta: float, detail: str = "") -> None:
        if any(e.kind == kind for e in self.events):
            return
        ev = Event(kind, t, math.degrees(theta), detail)
        self.events.append(ev)
        if self.failure is None and self.success_t is None:
            self.failure = ev
            self.stop_t = t + self.cfg.dropped_window

    def _sustained(self, key: str, bad: bool, t: float) -> bool:
        """True once `bad` has held for min_loss s."""
        if not bad:
            self.bad_since.pop(key, None)
            return False
        start = self.bad_since.setdefault(key, t)
        return t - start >= self.cfg.min_loss

    def update(self, t: float, part: PartState, contacts: dict[str, ContactSum], planned: PlanPoint) -> None:
        cfg, th = self.cfg, part.theta
        self.t = t
        self._track(contacts, planned)
        for name in CONTACTS:
            if contacts[name].count:
                self.last_seen[name] = t
            elif t - self.last_seen[name] > cfg.min_loss:
                self._event(f"{name}_lost", t, th, f"absent since t={self.last_seen[name]:.3f} s")
        self._finger_on_face(t, part, contacts["finger"], planned)
        self.theta_max = max(self.theta_max, th)
        if th < self.theta_max - math.radians(cfg.fall_deg):
            self._event("fell_back", t, th, f"from {math.degrees(self.theta_max):.1f} deg")
        if part.tilt > math.radians(cfg.tumble_deg) or th > self.theta_goal + math.radians(cfg.tumble_deg):
            self._event("tumbled", t, th, f"axis tilt {math.degrees(part.tilt):.1f} deg")
        if self.theta_max > self.progress[1] + math.radians(cfg.stall_deg):
            self.progress = (t, self.theta_max)
        elif t - self.progress[0] > cfg.stall_time and self.failure is None:
            self._event("stalled", t, th, f"less than {cfg.stall_deg} deg gained in {cfg.stall_time} s")
        if self.failure is None and self.success_t is None and th >= self.goal:
            self.success_t = t
            self.stop_t = t
        if self.stop_t is None and t >= self.t_max:
            self._event("timeout", t, th, f"goal not reached in {self.t_max:.1f} s")

    def _finger_on_face(self, t: float, part: PartState, finger: ContactSum, planned: PlanPoint) -> None:
        if not finger.count:
            self._sustained("off_face", False, t)
            return
        g = self.geom
        xs, ys = zip(*(part.to_body(q) for q in finger.points))
        x_b, y_b = float(np.mean(xs)), float(np.mean(ys))
        edge = 0.0005
        off = abs(x_b - g.L) > 0.001 or not (g.y_F - edge <= y_b <= g.y_F + g.w_F + edge)
        if self._sustained("off_face", off, t):
            self._event("finger_off_face", t, part.theta, f"contact at body ({x_b * 1e3:.1f}, {y_b * 1e3:.1f}) mm")
        p_y = y_b - g.y_F
        self.tracking.add("p_y", p_y - planned.p_y)
        ahead = p_y - planned.p_y > self.cfg.slip_tolerance
        if self._sustained("slip", ahead, t):
            self._event("finger_slipped", t, part.theta, f"p_y {p_y * 1e3:.1f} mm, plan {planned.p_y * 1e3:.1f} mm")

    def _track(self, contacts: dict[str, ContactSum], planned: PlanPoint) -> None:
        tr = self.tracking
        if not tr.n and contacts["finger"].normal <= 0:
            return  # tracking starts with the first finger contact (the filter starts at that value)
        alpha = self.alpha if tr.n else 1.0
        for name in CONTACTS:
            self.filtered[name] = self.filtered[name] + alpha * (np.asarray(contacts[name].force) - self.filtered[name])
        tr.n += 1
        tr.add("finger", float(np.linalg.norm(self.filtered["finger"] - np.asarray(planned.f_P))))
        tr.add("planned_finger", float(np.hypot(*planned.f_P)))
        # the plan's f_nA, f_nB are the normal forces: the wall pushes along +x, the floor along +y
        tr.add("wall", float(self.filtered["wall"][0] - planned.f_nA))
        tr.add("floor", float(self.filtered["floor"][1] - planned.f_nB))

    def verdict(self) -> dict:
        """success, reason, time_of_failure, events and the tracking record (for trials.json)."""
        fail = self.failure
        reason, when = (None, None) if fail is None else (fail.kind, fail.t)
        if fail is not None and fail.kind == "finger_lost":
            fell = next((e for e in self.events if e.kind == "fell_back" and e.t - fail.t <= self.cfg.dropped_window), None)
            if fell is not None:
                reason = "dropped"
        tr, cfg = self.tracking, self.cfg
        rms_planned = tr.rms("planned_finger")
        rel = tr.rms("finger") / rms_planned if rms_planned > 0 else float("nan")
        return {
            "success": fail is None and self.success_t is not None,
            "reason": reason,
            "time_of_failure": when,
            "theta_max_deg": round(math.degrees(self.theta_max), 3),
            "time_to_goal": self.success_t,
            "events": [e.as_dict() for e in self.events],
            "finger_force": {
                "rms_error": tr.rms("finger"), "rms_relative": rel, "peak_error": tr.peak["finger"],
                "rms_tolerance": cfg.force_rms_tolerance, "peak_tolerance": cfg.force_peak_tolerance,
                "within_tolerance": bool(rel <= cfg.force_rms_tolerance and tr.peak["finger"] <= cfg.force_peak_tolerance),
            },
            "contact_forces": {
                "wall_normal_rms_error": tr.rms("wall"), "wall_normal_peak_error": tr.peak["wall"],
                "floor_normal_rms_error": tr.rms("floor"), "floor_normal_peak_error": tr.peak["floor"],
            },
            "p_y": {"rms_error": math.sqrt(tr.sq["p_y"] / tr.n) if tr.n else None, "peak_error": tr.peak["p_y"]},
        }
