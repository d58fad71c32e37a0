"""The reference finger controller: planned force feed-forward + Cartesian impedance + force loop.

Every step t, at the measured angle theta:
  f = f_plan(theta) + K (x_target - x_tip) - D v_tip + f_loop (+ force noise)
where f_plan is the plan's finger force at theta (feed-forward) and x_target the fingertip centre at
the plan's contact point on the plan's own timeline: the knot the plan is at at time t, kept within
`lead_knots` of the knot at the measured angle (contact point + radius along the far face's
outward normal). So the drive is a function of the plan: a part on the plan's timeline feels no
spring, one that lags is pulled on by at most the plan's motion over `lead_knots` knots, one that
runs ahead is held back. K is the finger's own (`Finger.stiffness`: stiff along the planned force
and soft across it for an arm, isotropic for the floating finger, replay-notes), and f_loop an
optional PI on the measured contact force. `FingerController.drive` is what all but the feed-forward add
(docs/replay.md).
"""

from __future__ import annotations

import math

import numpy as np

from pivotspec import mechanics
from pivotspec.mechanics import Geometry

from .fingers import finger as finger_kind
from .profiles import ForceLoop, ReplayProfile
from .schedule import PlanPoint, PlanSchedule


def to_world3(xy) -> np.ndarray:
    """Plan world (x, y) -> PyBullet world (x, 0, z)."""
    return np.array([xy[0], 0.0, xy[1]])


def tip_target(geom: Geometry, theta: float, p_y: float, radius: float, edge_margin: float = 0.0) -> np.ndarray:
    """Sphere centre touching the far face at p_y [m] when the part is at theta [rad] with B on the
    floor and A on the wall (model.md 1.3): P + radius along +x_B. p_y is kept `edge_margin` inside
    the face's edges."""
    margin = min(edge_margin, geom.w_F / 2)
    p_y = min(max(p_y, margin), geom.w_F - margin)
    P = mechanics.body_to_world(geom, theta, geom.L, geom.y_F + p_y)
    return to_world3((float(P[0]) + radius * math.cos(theta), float(P[1]) + radius * math.sin(theta)))


class LowPass:
    """First-order low-pass of a vector at cutoff `hz`, sampled every `dt` s."""

    def __init__(self, hz: float, dt: float, size: int = 2):
        self.alpha = 1.0 - math.exp(-2 * math.pi * hz * dt)
        self.value = np.zeros(size)

    def __call__(self, x) -> np.ndarray:
        self.value = self.value + self.alpha * (np.asarray(x, dtype=float) - self.value)
        return self.value


class ForcePI:
    """PI on the in-plane finger-force error (commanded - measured, force on the part), only in contact."""

    def __init__(self, cfg: ForceLoop, dt: float):
        self.cfg, self.dt = cfg, dt
        self.filter = LowPass(cfg.cutoff_hz, dt)
        self.integral = np.zeros(2)

    def __call__(self, reference: np.ndarray, measured: np.ndarray, in_contact: bool) -> np.ndarray:
        if not self.cfg.enabled:
            return np.zeros(2)
        err = reference - self.filter(measured)
        if in_contact:
            cap = self.cfg.integrator_cap
            self.integral = np.clip(self.integral + self.cfg.ki * err * self.dt, -cap, cap)
        return self.cfg.kp * err + self.integral


class FingerController:
    """Desired fingertip force (PyBullet world, N) from the plan at the measured angle."""

    def __init__(self, schedule: PlanSchedule, profile: ReplayProfile, finger: str):
        self.schedule, self.profile = schedule, profile
        self.geom, self.mu_P = schedule.prob.geom, schedule.prob.mu_P
        self.gains = finger_kind(finger).stiffness(profile.section(finger))
        self.lead = profile.schedule.lead_knots
        self.loop = ForcePI(profile.force_loop, profile.engine.time_step)
        self.radius = profile.fingertip_radius
        self.drive = np.zeros(2)  # the last command's own contribution beyond the feed-forward, plan world (x, y) [N]

    def _feed_forward(self, now: PlanPoint, theta: float) -> np.ndarray:
        """The planned finger force (world x, y) at the measured angle, with its tangential part
        clipped to `cone_fraction` of the plan's cone: a plan at the cone's edge would slide the finger."""
        limit = self.profile.schedule.cone_fraction * self.mu_P * now.f_nP
        f_t = min(max(now.f_tP, -limit), limit)
        return np.asarray(mechanics.finger_force(theta, now.f_nP, f_t), dtype=float)

    def target_knot(self, t: float, now: PlanPoint) -> float:
        """The knot the impedance target is at: the plan's own at time t [s], within `lead_knots` of
        the knot `now.s` at the measured angle."""
        return min(max(self.schedule.knot_at_time(t), now.s - self.lead), now.s + self.lead)

    def command(
        self,
        t: float,
        theta: float,
        tip_pos: np.ndarray,
        tip_vel: np.ndarray,
        measured_xy: np.ndarray,
        in_contact: bool,
        noise_xy: np.ndarray,
    ) -> tuple[np.ndarray, PlanPoint, np.ndarray]:
        """(force on the fingertip, the plan point used for feed-forward, the impedance target) at time t [s]."""
        now = self.schedule.at(theta)
        goal = self.schedule.at_knot(self.target_knot(t, now))
        target = tip_target(self.geom, goal.theta, goal.p_y, self.radius, self.profile.schedule.edge_margin)
        f_plan = self._feed_forward(now, theta)
        K = self.gains.matrix(to_world3(f_plan))
        D = np.diag([self.gains.damping, self.gains.out_of_plane_damping, self.gains.damping])
        force = to_world3(f_plan) + K @ (target - tip_pos) - D @ tip_vel
        # the force loop makes the contact force follow the whole command (feed-forward and
        # impedance), so it corrects the arm's dynamics without cancelling the impedance's drive;
        # noise acts through the loop when it runs, on the command otherwise (docs/replay.md)
        reference = force[[0, 2]]
        loop = self.loop(reference, measured_xy + noise_xy, in_contact)
        extra = loop if self.profile.force_loop.enabled else noise_xy
        force = force + to_world3(extra)
        # what the controller adds to the plan (impedance, damping, force loop; noise excluded): the
        # drive the study weighs against the plan's margins
        self.drive = force[[0, 2]] - f_plan - (0.0 if self.profile.force_loop.enabled else noise_xy)
        return force, now, target
