"""The judge: did the replay pivot the part, as planned, and if not, why and when (docs/replay.md).

Two verdicts:
- `pivoted`: theta reached the goal band (theta >= goal - `goal_tolerance_deg`) with every contact
  kept, then SETTLED: stayed in the band, with the wall and floor contacts kept, for `hold_time` s
  (the controller holds the plan's last knot; the finger may come off during the hold).
- `as_planned`: pivoted, the finger force tracked the plan (relative RMS error <=
  `force_rms_tolerance`, peak error <= `force_peak_tolerance` [N]) and the timeline was kept (the
  measured angle at most `timeline_tolerance` s behind or ahead of the plan's own timeline);
  `misses` says which of "force_rms", "force_peak", "timeline" failed a pivoted trial.
The force tracking, the timeline and the controller's drive are measured over one window: from
the first finger contact to the first step in the goal band (to the end when it was never reached).

A contact counts as lost only after `min_loss` s of absence (contact forces chatter); so does a
finger off the face or slipped. The first failure sets `reason` (None iff pivoted):
  wall_lost, floor_lost, finger_lost  no contact point with that body for min_loss s
  dropped          finger_lost, then fell_back within `dropped_window` s
  finger_off_face  the finger contact left the far face (while turning)
  finger_slipped   p_y more than `slip_tolerance` m from the controller's reference (the plan's p_y
                   kept the edge margin inside the face), either way: the detail says "up" or "down"
  fell_back        theta dropped `fall_deg` below its maximum (in the hold too, where it left the band first)
  tumbled          the pivot axis tilted `tumble_deg`, or theta passed the plan's goal + tumble_deg
  stalled          theta gained less than `stall_deg` in `stall_time` s more than the plan's own
                   timeline takes to gain it from there (a plan may hold an angle for a while)
  timeout          the goal band not reached in `t_max` s
  unsettled        in the hold, theta left the goal band without falling back
After the first failure the judge goes on `dropped_window` s to record what follows (`events`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pivotspec.mechanics import Geometry

from .profiles import Judge as JudgeCfg
from .scene import ContactSum, PartState
from .schedule import PlanPoint, PlanSchedule

CONTACTS = ("wall", "floor", "finger")
MISSES = ("force_rms", "force_peak", "timeline")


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
    """Running sums over the window of measured-minus-planned errors (forces on the part [N], finger
    position p_y [m]), of the planned finger force's norm [N] and of the drive's norm [N]."""

    n: int = 0
    sq: dict = field(
        default_factory=lambda: {k: 0.0 for k in ("finger", "wall", "floor", "planned_finger", "p_y", "drive")}
    )
    peak: dict = field(default_factory=lambda: {k: 0.0 for k in ("finger", "wall", "floor", "p_y", "drive")})

    def add(self, name: str, err: float) -> None:
        self.sq[name] += err * err
        if name in self.peak:
            self.peak[name] = max(self.peak[name], abs(err))

    def rms(self, name: str) -> float:
        return math.sqrt(self.sq[name] / self.n) if self.n else float("nan")


class ReplayJudge:
    """Fed every step with the measured state; `done` once the verdict is settled.

    cfg: the thresholds; geom: the part; schedule: the plan (its timeline); t_max: time limit [s];
    dt: step [s]; edge_margin: the controller's edge offset of p_y [m] (profile.schedule.edge_margin).
    """

    def __init__(
        self, cfg: JudgeCfg, geom: Geometry, schedule: PlanSchedule, t_max: float, dt: float, edge_margin: float
    ):
        self.cfg, self.geom, self.schedule, self.dt = cfg, geom, schedule, dt
        self.theta_goal, self.t_max = schedule.theta_goal, t_max
        self.goal = self.theta_goal - math.radians(cfg.goal_tolerance_deg)  # the band's lower edge [rad]
        self.margin = min(edge_margin, geom.w_F / 2)  # p_y reference kept this far inside the face [m]
        self.last_seen = {c: 0.0 for c in CONTACTS}
        self.bad_since: dict[str, float] = {}
        self.events: list[Event] = []
        self.failure: Event | None = None
        self.time_to_goal: float | None = None  # first step in the goal band [s]
        self.settled_at: float | None = None  # end of the hold [s]
        self.theta_max = 0.0
        self.stall_deadline: float | None = None  # stalled if theta gained no stall_deg by then [s]
        self.progress = 0.0  # theta_max at the last gain [rad]
        self.filtered = {c: np.zeros(2) for c in CONTACTS}
        self.touched = False  # the finger has touched the part: the filter runs, the window is open
        self.alpha = 1.0 - math.exp(-dt / cfg.filter_tau)
        self.tracking = Tracking()
        self.lag = self.lead = 0.0  # behind / ahead of the plan's timeline, the most over the window [s]
        self.stop_t: float | None = None
        self.t = 0.0

    @property
    def done(self) -> bool:
        """The verdict is settled: the hold ended, or `dropped_window` s after the first failure."""
        return self.stop_t is not None and self.t >= self.stop_t

    def _event(self, kind: str, t: float, theta: float, detail: str = "") -> None:
        if any(e.kind == kind for e in self.events):
            return
        ev = Event(kind, t, math.degrees(theta), detail)
        self.events.append(ev)
        if self.failure is None and self.settled_at is None:
            self.failure = ev
            self.stop_t = t + self.cfg.dropped_window

    def _sustained(self, key: str, bad: bool, t: float) -> bool:
        """True once `bad` has held for min_loss s."""
        if not bad:
            self.bad_since.pop(key, None)
            return False
        start = self.bad_since.setdefault(key, t)
        return t - start >= self.cfg.min_loss

    def update(
        self, t: float, part: PartState, contacts: dict[str, ContactSum], planned: PlanPoint, drive: np.ndarray
    ) -> None:
        """One step at time t [s]: the measured part and contacts, the plan point the controller
        used, and the controller's drive (in-plane, plan world (x, y) [N])."""
        cfg, th = self.cfg, part.theta
        self.t = t
        turning = self.time_to_goal is None  # not yet in the goal band: the window, and the finger is judged
        self._filter(contacts)
        for name in CONTACTS if turning else ("wall", "floor"):
            if contacts[name].count:
                self.last_seen[name] = t
            elif t - self.last_seen[name] > cfg.min_loss:
                self._event(f"{name}_lost", t, th, f"absent since t={self.last_seen[name]:.3f} s")
        p_y = self._finger_on_face(t, part, contacts["finger"], planned) if turning else None
        self.theta_max = max(self.theta_max, th)
        if th < self.theta_max - math.radians(cfg.fall_deg):
            self._event("fell_back", t, th, f"from {math.degrees(self.theta_max):.1f} deg")
        if part.tilt > math.radians(cfg.tumble_deg) or th > self.theta_goal + math.radians(cfg.tumble_deg):
            self._event("tumbled", t, th, f"axis tilt {math.degrees(part.tilt):.1f} deg")
        if turning:
            self._stall(t, th)
            if self.failure is None and th >= self.goal:
                self.time_to_goal = t
            elif self.failure is None and t >= self.t_max:
                self._event("timeout", t, th, f"goal band not reached in {self.t_max:.1f} s")
            if self.touched:
                self._track(t, th, planned, p_y, drive)
        elif self.failure is None:
            assert self.time_to_goal is not None  # not turning: in the goal band since then
            if th < self.goal:
                self._event("unsettled", t, th, f"left the goal band {t - self.time_to_goal:.3f} s into the hold")
            elif t - self.time_to_goal >= cfg.hold_time - 1e-9:
                self.settled_at = self.stop_t = t

    def _stall(self, t: float, th: float) -> None:
        """stalled: no gain of stall_deg by the deadline: the last gain + the time the plan takes from
        that angle to stall_deg further (earliest time to earliest time) + stall_time."""
        cfg, step = self.cfg, math.radians(self.cfg.stall_deg)
        if self.stall_deadline is None or self.theta_max > self.progress + step:
            self.progress = self.theta_max
            plan_takes = (
                self.schedule.time_window(self.progress + step)[0] - self.schedule.time_window(self.progress)[0]
            )
            self.stall_deadline = t + plan_takes + cfg.stall_time
        elif t > self.stall_deadline and self.failure is None:
            self._event(
                "stalled",
                t,
                th,
                f"less than {cfg.stall_deg} deg gained from {math.degrees(self.progress):.1f} deg "
                f"by t={self.stall_deadline:.3f} s",
            )

    def p_y_reference(self, planned: PlanPoint) -> tuple[float, float]:
        """The controller's p_y [m] at the measured angle: the plan's (a span where the plan slides
        the finger at that angle), kept `edge_margin` inside the far face's edges."""
        lo, hi = (min(max(y, self.margin), self.geom.w_F - self.margin) for y in planned.p_y_span)
        return lo, hi

    def p_y_error(self, p_y: float, planned: PlanPoint) -> float:
        """Signed distance [m] of the measured p_y from the reference span (0 inside it)."""
        lo, hi = self.p_y_reference(planned)
        return p_y - hi if p_y > hi else p_y - lo if p_y < lo else 0.0

    def _finger_on_face(self, t: float, part: PartState, finger: ContactSum, planned: PlanPoint) -> float | None:
        """Checks the finger contact on the far face and its slip; its p_y [m] (None: no contact)."""
        if not finger.count:
            for key in ("off_face", "slip_up", "slip_down"):
                self._sustained(key, False, t)
            return None
        g, cfg = self.geom, self.cfg
        xs, ys = zip(*(part.to_body(q) for q in finger.points))
        x_b, y_b = float(np.mean(xs)), float(np.mean(ys))
        edge = 0.0005
        off = abs(x_b - g.L) > 0.001 or not (g.y_F - edge <= y_b <= g.y_F + g.w_F + edge)
        if self._sustained("off_face", off, t):
            self._event("finger_off_face", t, part.theta, f"contact at body ({x_b * 1e3:.1f}, {y_b * 1e3:.1f}) mm")
        p_y = y_b - g.y_F
        err = self.p_y_error(p_y, planned)
        for way, bad in (("up", err > cfg.slip_tolerance), ("down", -err > cfg.slip_tolerance)):
            if self._sustained(f"slip_{way}", bad, t):
                lo, hi = self.p_y_reference(planned)
                span = f"{lo * 1e3:.1f} mm" if hi - lo < 5e-5 else f"{lo * 1e3:.1f}-{hi * 1e3:.1f} mm"
                self._event(
                    "finger_slipped",
                    t,
                    part.theta,
                    f"{way}: p_y {p_y * 1e3:.1f} mm, reference {span} (plan {planned.p_y * 1e3:.1f} mm)",
                )
        return p_y

    def _filter(self, contacts: dict[str, ContactSum]) -> None:
        """Low-pass the contact forces from the first finger contact on (starting at that value)."""
        if not self.touched and contacts["finger"].normal <= 0:
            return
        alpha = self.alpha if self.touched else 1.0
        self.touched = True
        for name in CONTACTS:
            self.filtered[name] = self.filtered[name] + alpha * (np.asarray(contacts[name].force) - self.filtered[name])

    def _track(self, t: float, th: float, planned: PlanPoint, p_y: float | None, drive: np.ndarray) -> None:
        """One step of the window: force and p_y errors, the drive, the lag and lead on the plan's timeline."""
        tr = self.tracking
        tr.n += 1
        tr.add("finger", float(np.linalg.norm(self.filtered["finger"] - np.asarray(planned.f_P))))
        tr.add("planned_finger", float(np.hypot(*planned.f_P)))
        # the plan's f_nA, f_nB are the normal forces: the wall pushes along +x, the floor along +y
        tr.add("wall", float(self.filtered["wall"][0] - planned.f_nA))
        tr.add("floor", float(self.filtered["floor"][1] - planned.f_nB))
        tr.add("drive", float(np.linalg.norm(drive)))
        if p_y is not None:
            tr.add("p_y", self.p_y_error(p_y, planned))
        t_lo, t_hi = self.schedule.time_window(th)
        self.lag, self.lead = max(self.lag, t - t_hi), max(self.lead, t_lo - t)

    def verdict(self) -> dict:
        """The two verdicts, the reason and the tracking record (for trials.json)."""
        fail, cfg, tr = self.failure, self.cfg, self.tracking
        reason, when = (None, None) if fail is None else (fail.kind, fail.t)
        if fail is not None and fail.kind in ("finger_lost", "unsettled"):
            fell = next((e for e in self.events if e.kind == "fell_back" and e.t - fail.t <= cfg.dropped_window), None)
            if fell is not None:
                reason = "dropped" if fail.kind == "finger_lost" else "fell_back"
        pivoted = fail is None and self.settled_at is not None
        rms_planned = tr.rms("planned_finger")
        rel = tr.rms("finger") / rms_planned if rms_planned > 0 else float("nan")
        kept = {
            "force_rms": rel <= cfg.force_rms_tolerance,
            "force_peak": tr.peak["finger"] <= cfg.force_peak_tolerance,
            "timeline": self.lag <= cfg.timeline_tolerance and self.lead <= cfg.timeline_tolerance,
        }
        misses = [m for m in MISSES if not kept[m]] if pivoted else []
        return {
            "pivoted": pivoted,
            "as_planned": pivoted and not misses,
            "misses": misses,
            "reason": reason,
            "time_of_failure": when,
            "theta_max_deg": round(math.degrees(self.theta_max), 3),
            "time_to_goal": self.time_to_goal,
            "settled_at": self.settled_at,
            "events": [e.as_dict() for e in self.events],
            "finger_force": {
                "rms_error": tr.rms("finger"),
                "rms_relative": rel,
                "peak_error": tr.peak["finger"],
                "rms_tolerance": cfg.force_rms_tolerance,
                "peak_tolerance": cfg.force_peak_tolerance,
                "within_tolerance": bool(kept["force_rms"] and kept["force_peak"]),
            },
            "timeline": {
                "max_lag": self.lag,
                "max_lead": self.lead,
                "tolerance": cfg.timeline_tolerance,
                "within_tolerance": bool(kept["timeline"]),
            },
            "drive": {"rms": tr.rms("drive"), "peak": tr.peak["drive"]},
            "contact_forces": {
                "wall_normal_rms_error": tr.rms("wall"),
                "wall_normal_peak_error": tr.peak["wall"],
                "floor_normal_rms_error": tr.rms("floor"),
                "floor_normal_peak_error": tr.peak["floor"],
            },
            "p_y": {"rms_error": math.sqrt(tr.sq["p_y"] / tr.n) if tr.n else None, "peak_error": tr.peak["p_y"]},
        }
