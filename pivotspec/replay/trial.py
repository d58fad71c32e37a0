"""One seeded replay trial: perturb the true parameters, simulate, judge (deterministic per seed).

A trial's randomness comes only from `numpy.random.SeedSequence(seed)` (friction errors, force
noise) and each trial opens its own `p.DIRECT` connection with deterministic overlapping pairs, so
the same seed gives the same result in any process (tests/replay checks it across processes).
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from pivotspec import interrupt
from pivotspec.model import Plan, plan_task
from pivotspec.spec import Spec

from .control import FingerController, tip_target, to_world3
from .fingers import Finger
from .fingers import finger as finger_kind
from .judge import ReplayJudge
from .mpc import MpcController, MpcSettings
from .profiles import ReplayProfile
from .scene import Scene, TrueParams, make_client
from .schedule import PlanSchedule


@dataclass(frozen=True)
class Perturbation:
    """What the trial changes from the plan (None: the plan's own value)."""

    mass: float | None = None  # true mass [kg]
    com: tuple[float, float] = (0.0, 0.0)  # CoM shift in the body frame (x_B, y_B) [m]
    mu: dict[str, float] = field(default_factory=dict)  # true pair coefficients: wall, floor, finger
    mu_noise: float = 0.0  # relative friction error: each mu times (1 + N(0, sigma)) per trial
    force_noise: float = 0.0  # finger-force noise, N per axis (std), white per step, 50 Hz filtered
    withdraw_at_deg: float | None = None  # test hook: the finger lets go (force 0) and backs off at this angle
    # scripted push (tests, studies): at this angle [deg] the floating finger is moved push_mm [mm] along
    # the far face (+: toward its top edge) in one step, as a knock that makes the contact slip would
    push_at_deg: float | None = None
    push_mm: float = 0.0

    def __post_init__(self):
        """ValueError for what no part or noise can be (trials.json would hold NaN, or the
        inertia overflow): every value finite, the mass > 0, frictions and noises >= 0."""
        values = {
            "true mass": self.mass,
            "true CoM shift dx": self.com[0],
            "true CoM shift dy": self.com[1],
            "friction noise": self.mu_noise,
            "force noise": self.force_noise,
            "push": self.push_mm,
            **{f"true mu {k}": v for k, v in self.mu.items()},
        }
        for name, value in values.items():
            if value is not None and not math.isfinite(value):
                raise ValueError(f"{name}: expected a finite number, got {value}")
        if self.mass is not None and self.mass <= 0:
            raise ValueError(f"true mass: expected a number > 0 kg, got {self.mass}")
        for name in ("friction noise", "force noise", *(f"true mu {k}" for k in self.mu)):
            value = values[name]
            if value is not None and value < 0:
                raise ValueError(f"{name}: expected a number >= 0, got {value}")

    def com_problem(self, geom) -> str | None:
        """Why the shifted CoM is no CoM of the part `geom` (None: it lies in the box that holds its
        rectangles, body frame)."""
        lo_x, hi_x, lo_y, hi_y = geom.extent
        x, y = geom.c_x + self.com[0], geom.c_y + self.com[1]
        if lo_x <= x <= hi_x and lo_y <= y <= hi_y:
            return None
        return (
            f"the shifted CoM ({1e3 * x:g}, {1e3 * y:g}) mm lies outside the part "
            f"({1e3 * lo_x:g}..{1e3 * hi_x:g} mm along x_B, {1e3 * lo_y:g}..{1e3 * hi_y:g} mm along y_B)"
        )


@dataclass(frozen=True)
class TrialSpec:
    """Everything a worker needs: the plan (JSON text), the trial's seed and settings."""

    plan_json: str
    seed: int
    finger: str
    profile: ReplayProfile
    perturbation: Perturbation = Perturbation()
    record: str | None = None  # MCAP path
    record_hz: float = 100.0
    series: bool = False  # return the measured-against-planned time series (series.py)
    frames: int = 0  # return this many rendered frames (frames.py); 0: none
    control: MpcSettings | None = None  # None: open loop; else re-plan by MPC (mpc.py)


def true_params(plan_spec: Spec, pert: Perturbation, rng: np.random.Generator) -> TrueParams:
    """The simulated mass, CoM and frictions: the given values (or the plan's), then friction error."""
    c = plan_spec.contacts
    nominal = {"wall": c.wall.mu, "floor": c.floor.mu, "finger": c.finger.mu} | pert.mu
    factors = 1.0 + pert.mu_noise * rng.standard_normal(3) if pert.mu_noise > 0 else np.ones(3)
    mu = {k: float(max(0.01, v * f)) for (k, v), f in zip(sorted(nominal.items()), factors)}
    mass = pert.mass if pert.mass is not None else plan_spec.object.mass
    return TrueParams(
        mass=float(mass),
        com_dx=pert.com[0],
        com_dy=pert.com[1],
        mu_wall=mu["wall"],
        mu_floor=mu["floor"],
        mu_finger=mu["finger"],
    )


def make_finger(kind: str, scene: Scene, profile: ReplayProfile, start: np.ndarray) -> Finger:
    """The registered finger `kind` in `scene`, its fingertip centre at `start` (ValueError for an unknown name)."""
    return finger_kind(kind)(scene, profile, start)


def run_trial(ts: TrialSpec) -> dict:
    """Simulate one trial and return its trials.json record."""
    wall0 = time.perf_counter()
    plan = Plan.model_validate_json(ts.plan_json)
    spec, prob = plan_task(plan)
    sched = PlanSchedule(plan, prob)
    rng = np.random.default_rng(np.random.SeedSequence(ts.seed))
    true = true_params(spec, ts.perturbation, rng)
    eng = ts.profile.engine
    dt = eng.time_step
    bc = make_client(eng)
    try:
        scene = Scene(bc, prob.geom, spec.object.depth, true, theta0=prob.theta_start)
        start = tip_target(
            prob.geom, prob.theta_start, prob.p_y_start, ts.profile.fingertip_radius, ts.profile.schedule.edge_margin
        )
        finger = make_finger(ts.finger, scene, ts.profile, start)
        ctrl = FingerController(sched, ts.profile, ts.finger)
        mpc = None if ts.control is None else MpcController(ts.plan_json, plan, prob, ts.control, ctrl)
        t_max = ts.profile.judge.time_factor * sched.duration + 2.0
        judge = ReplayJudge(ts.profile.judge, prob.geom, sched, t_max, dt, ts.profile.schedule.edge_margin)
        observers = {}
        try:
            with interrupt.deferred():  # a signal while the recorder opens its file: raised once `observers` holds it
                observers = _observers(ts, scene, finger, prob, judge, dt)
            steps = _simulate(ts, scene, finger, ctrl, mpc, judge, rng, list(observers.values()), dt)
        except BaseException:  # an interrupt or an error: nothing half-written stays (the recording)
            for obs in observers.values():
                if hasattr(obs, "abort"):
                    obs.abort()
            raise
        for obs in observers.values():
            obs.close(judge)
    finally:
        bc.disconnect()
    wall = time.perf_counter() - wall0
    sim_time = steps * dt
    extra = {}
    if "series" in observers:
        extra["series"] = observers["series"].as_dict()
    if "frames" in observers:
        extra["frames"] = observers["frames"].frames
    if mpc is not None:
        extra["mpc"] = mpc.record()
    return {
        "seed": ts.seed,
        "finger": ts.finger,
        "profile": ts.profile.name,
        **judge.verdict(),
        "true_params": asdict(true),
        "joint_margins": finger.joint_margins(),
        "sim_time": round(sim_time, 4),
        "wall_time": round(wall, 3),
        **extra,
    }


def _observers(ts: TrialSpec, scene: Scene, finger, prob, judge: ReplayJudge, dt: float) -> dict:
    """What watches the trial besides the judge, each with `log(t, part, contacts, planned, target,
    judge)` every step and `close(judge)` at the end: the MCAP recorder, the series, the frames;
    the recorder and the series also take every MPC re-plan's record (`replan(entry)`)."""
    observers: dict = {}  # name -> an observer (duck-typed: log, close, replan)
    if ts.record:
        from .record import Recorder

        observers["record"] = Recorder(Path(ts.record), scene, finger, prob, ts.record_hz, mpc=ts.control is not None)
    if ts.series:
        from .series import SeriesLog

        observers["series"] = SeriesLog()
    if ts.frames > 0:
        from .frames import FrameCapture

        # judge.goal: the goal band's edge
        observers["frames"] = FrameCapture(scene, prob.geom, prob.theta_start, judge.goal, ts.frames, dt)
    return observers


def _push(finger, theta: float, push: float) -> None:
    """Move the floating finger `push` [m] along the far face (+y_B at angle theta [rad]) in one step."""
    finger.displace(to_world3((-push * math.sin(theta), push * math.cos(theta))))


def _simulate(
    ts: TrialSpec,
    scene: Scene,
    finger,
    ctrl: FingerController,
    mpc: MpcController | None,
    judge: ReplayJudge,
    rng: np.random.Generator,
    observers,
    dt: float,
) -> int:
    """The control loop at the engine's step; returns the number of steps simulated."""
    dist = ts.profile.judge.contact_distance
    sigma = ts.perturbation.force_noise
    withdraw = None if ts.perturbation.withdraw_at_deg is None else math.radians(ts.perturbation.withdraw_at_deg)
    push_at = None if ts.perturbation.push_at_deg is None else math.radians(ts.perturbation.push_at_deg)
    if push_at is not None and not hasattr(finger, "displace"):
        raise ValueError(f"push: only the floating finger can be displaced, not {finger.name!r}")
    bodies = {"wall": scene.wall, "floor": scene.floor, "finger": finger.body}
    released: np.ndarray | None = None
    step = 0
    while not judge.done:
        t = step * dt
        part = scene.part_state()
        contacts = scene.contacts(bodies, dist)
        tip = finger.tip()
        noise = sigma * rng.standard_normal(2) if sigma > 0 else np.zeros(2)
        measured = np.asarray(contacts["finger"].force)
        if mpc is not None and (entry := mpc.update(t, part, tip.pos, judge.time_to_goal is None)) is not None:
            for obs in observers:
                if hasattr(obs, "replan"):
                    obs.replan(entry)
        force, planned, target = ctrl.command(
            t, part.theta, tip.pos, tip.vel, measured, contacts["finger"].count > 0, noise
        )
        if withdraw is not None and (released is not None or part.theta >= withdraw):
            released = tip.pos + np.array([0.03, 0.0, 0.0]) if released is None else released
            target = released
            force = 30.0 * (released - tip.pos) - 2.0 * tip.vel  # back off and hold
        finger.apply(force)
        judge.update(t, part, contacts, planned, ctrl.drive)
        for obs in observers:
            obs.log(t, part, contacts, planned, target, judge)
        if push_at is not None and part.theta >= push_at:
            _push(finger, part.theta, 1e-3 * ts.perturbation.push_mm)
            push_at = None
        scene.step()
        step += 1
    return step
