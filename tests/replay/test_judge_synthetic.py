"""The judge on synthetic state sequences, no simulator (docs/replay.md, the judge): every reason,
each threshold just inside (not triggered) and just outside (triggered), and the two verdicts.

A sequence follows the execution-limited gear-1 plan's own timeline (conftest `gear1_exec_run`:
0 -> 85.3 deg in 2.2 s, a hold at 85.3 deg to 5.7 s, 90 deg at 6 s): theta(t) is the plan's at t,
the finger touches the far face at the controller's p_y reference (the plan's, kept the edge
margin inside the face) with the plan's force at the measured angle, the wall and floor push
with the plan's normal forces, the drive is zero. Each case changes one thing (`change`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import pytest

from pivotspec.model import problem_from_spec
from pivotspec.replay.judge import ReplayJudge
from pivotspec.replay.profiles import Judge
from pivotspec.replay.scene import ContactSum, PartState
from pivotspec.replay.schedule import PlanPoint, PlanSchedule
from pivotspec.spec import Spec

DT = 0.001
EDGE = 0.003  # the controller's edge margin [m] (the default profile's)
CFG = Judge()
TOL = CFG.slip_tolerance
RAD = math.radians
NO_CONTACT = ContactSum(0, 0.0, (0.0, 0.0), ())


@pytest.fixture(scope="module")
def sched(gear1_exec_run) -> PlanSchedule:
    plan = gear1_exec_run.plan
    return PlanSchedule(plan, problem_from_spec(Spec.model_validate(plan.spec)))


@dataclass
class Step:
    """What one step feeds the judge; a case's `change(step)` edits it."""

    t: float
    theta: float
    planned: PlanPoint
    p_y: float  # finger contact on the far face [m]
    x_off: float = 0.0  # finger contact off the face's plane, along x_B [m]
    tilt: float = 0.0  # [rad]
    wall: bool = True
    floor: bool = True
    finger: bool = True
    finger_force: tuple[float, float] = (0.0, 0.0)  # measured force on the part [N]; default: the plan's
    drive: tuple[float, float] = (0.0, 0.0)


def on_plan(sched: PlanSchedule, delay: float = 0.0):
    """theta(t): the plan's own timeline, `delay` s late (negative: early), held at the ends."""
    return lambda t: float(np.interp(t - delay, sched.times, sched.theta))


def reference(planned: PlanPoint, w_F: float, edge: float = EDGE) -> float:
    """The contract's p_y reference: the plan's p_y clipped to [m, w_F - m], m = min(edge, w_F / 2)."""
    m = min(edge, w_F / 2)
    return min(max(planned.p_y, m), w_F - m)


def part_at(geom, theta: float, tilt: float) -> PartState:
    """The part at theta [rad] with B on the floor and A on the wall (turned about -y)."""
    c, s = math.cos(theta), math.sin(theta)
    R = np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])
    B = (geom.w_wall * s, 0.0)
    return PartState(theta=theta, B=B, tilt=tilt, R=R, origin=np.array([B[0], 0.0, B[1]]), omega=0.0)


def contacts_of(step: Step, part: PartState, geom) -> dict[str, ContactSum]:
    pl = step.planned
    at = part.origin + part.R @ np.array([geom.L + step.x_off, 0.0, geom.y_F + step.p_y])
    finger = ContactSum(1, max(pl.f_nP, 1e-3), step.finger_force, (tuple(at),))
    wall = ContactSum(1, pl.f_nA, (pl.f_nA, 0.0), ((0.0, 0.0, 0.01),))
    floor = ContactSum(1, pl.f_nB, (0.0, pl.f_nB), ((0.04, 0.0, 0.0),))
    return {
        "wall": wall if step.wall else NO_CONTACT,
        "floor": floor if step.floor else NO_CONTACT,
        "finger": finger if step.finger else NO_CONTACT,
    }


def run(
    sched: PlanSchedule,
    change=None,
    theta=None,
    cfg: Judge = CFG,
    edge: float = EDGE,
    t_max: float | None = None,
    t_end: float = 15.0,
) -> dict:
    """Feed the judge step by step until it is done; its verdict."""
    geom = sched.prob.geom
    judge = ReplayJudge(cfg, geom, sched, t_max or cfg.time_factor * sched.duration + 2.0, DT, edge)
    theta = theta or on_plan(sched)
    k = 0
    while not judge.done:
        t = k * DT
        assert t < t_end, "the judge never came to a verdict"
        th = theta(t)
        planned = sched.at(th)  # what the controller asks for at the measured angle
        step = Step(t, th, planned, reference(planned, geom.w_F, edge), finger_force=planned.f_P)
        if change is not None:
            change(step)
        part = part_at(geom, step.theta, step.tilt)
        judge.update(t, part, contacts_of(step, part, geom), step.planned, np.asarray(step.drive, dtype=float))
        k += 1
    return judge.verdict()


def during(t0: float, t1: float, **values):
    """A change: these Step values from t0 to t1 [s]."""

    def change(step: Step) -> None:
        if t0 <= step.t < t1:
            for name, value in values.items():
                setattr(step, name, value(step) if callable(value) else value)

    return change


def band(sched) -> float:
    return sched.theta_goal - RAD(CFG.goal_tolerance_deg)


@pytest.fixture(scope="module")
def clean(sched) -> dict:
    return run(sched)


def test_a_replay_on_the_plan_s_timeline_and_forces_pivots_as_planned(sched, clean):
    v = clean
    assert v["pivoted"] and v["as_planned"] and v["misses"] == [] and v["reason"] is None and v["events"] == []
    t_band = sched.time_window(band(sched))[0]  # the plan's own time at the goal band (5.88 s)
    assert v["time_to_goal"] == pytest.approx(t_band, abs=DT)
    assert v["settled_at"] == pytest.approx(v["time_to_goal"] + CFG.hold_time, abs=DT / 2)
    assert v["timeline"]["max_lag"] < 1e-6 and v["timeline"]["max_lead"] < 1e-6 and v["timeline"]["within_tolerance"]
    assert (
        v["finger_force"]["within_tolerance"] and v["finger_force"]["rms_relative"] < 0.05
    )  # the 10 ms filter's lag only
    assert v["drive"] == {"rms": 0.0, "peak": 0.0} and v["p_y"]["peak_error"] < 1e-12


def _held(sched, late: float, t0: float = 1.0):
    """theta on the plan to t0 (45 deg), held there until the plan `late` s late passes it."""
    plan, behind = on_plan(sched), on_plan(sched, late)
    return lambda t: plan(t) if t < t0 else max(plan(t0), behind(t))


# reason, change or theta, expected time of failure [s] (None: not checked)
WINDOW = (1.0, 99.0)  # from t = 1 s (45 deg, the plan's p_y 14 mm) to the end
REASONS = {
    "wall_lost": (during(*WINDOW, wall=False), 1.0 + CFG.min_loss),
    "floor_lost": (during(*WINDOW, floor=False), 1.0 + CFG.min_loss),
    "finger_lost": (during(*WINDOW, finger=False), 1.0 + CFG.min_loss),
    "finger_off_face": (during(*WINDOW, x_off=0.0015), 1.0 + CFG.min_loss),
    "finger_slipped up": (during(*WINDOW, p_y=lambda s: s.p_y + 0.005), 1.0 + CFG.min_loss),
    "finger_slipped down": (during(*WINDOW, p_y=lambda s: s.p_y - 0.005), 1.0 + CFG.min_loss),
    "tumbled by tilt": (during(*WINDOW, tilt=RAD(11)), 1.0),
    "tumbled past goal": (during(6.0, 99.0, theta=RAD(101)), 6.0),  # in the hold
    "unsettled": (during(6.1, 99.0, theta=RAD(86.5)), 6.1),  # left the band, 3.5 deg below its maximum
    "wall_lost in the hold": (during(6.0, 99.0, wall=False), 6.0 + CFG.min_loss),
    "floor_lost in the hold": (during(6.0, 99.0, floor=False), 6.0 + CFG.min_loss),
}


@pytest.mark.parametrize("case", list(REASONS))
def test_each_reason(sched, case):
    change, when = REASONS[case]
    v = run(sched, change)
    reason = case.split()[0]
    assert not v["pivoted"] and not v["as_planned"] and v["misses"] == []
    assert v["reason"] == reason, v["events"]
    assert v["time_of_failure"] == pytest.approx(when, abs=1.5 * DT)
    if reason == "finger_slipped":
        assert v["events"][0]["detail"].startswith(case.split()[1] + ":"), v["events"][0]


def _dip(sched, depth_deg: float, t0: float = 1.0, width: float = 0.1):
    """theta on the plan to t0, down by depth_deg at t0 + width, back at t0 + 2 width, then the plan
    2 width late (theta_max stays the t0 value through the dip)."""
    plan, late = on_plan(sched), on_plan(sched, 2 * width)
    top, d = plan(t0), RAD(depth_deg)

    def theta(t: float) -> float:
        if t < t0:
            return plan(t)
        if t < t0 + 2 * width:
            return top - d * (1.0 - abs(t - t0 - width) / width)
        return late(t)

    return theta


def _fall(sched, t0: float, rate_deg: float = 100.0):
    """theta on the plan to t0, then falling at rate_deg per s."""
    plan = on_plan(sched)
    return lambda t: plan(t) if t < t0 else plan(t0) - RAD(rate_deg) * (t - t0)


def test_fell_back_dropped_and_a_fall_in_the_hold(sched):
    v = run(sched, theta=_fall(sched, 1.0))
    assert v["reason"] == "fell_back" and v["time_of_failure"] == pytest.approx(1.05, abs=1.5 * DT)
    # the finger lost, then the fall within dropped_window: dropped, at the time the finger was lost
    v = run(sched, during(*WINDOW, finger=False), theta=_fall(sched, 1.1))
    assert v["reason"] == "dropped" and v["time_of_failure"] == pytest.approx(1.0 + CFG.min_loss, abs=1.5 * DT)
    assert [e["kind"] for e in v["events"]] == ["finger_lost", "fell_back"]
    # the fall after dropped_window: finger_lost alone (the judge stops dropped_window after it)
    v = run(sched, during(*WINDOW, finger=False), theta=_fall(sched, 1.0 + CFG.min_loss + CFG.dropped_window))
    assert v["reason"] == "finger_lost" and [e["kind"] for e in v["events"]] == ["finger_lost"]
    # in the hold: it leaves the band (unsettled), then falls fall_deg below its maximum: fell_back
    v = run(sched, theta=_fall(sched, 6.1))
    assert v["reason"] == "fell_back" and [e["kind"] for e in v["events"]] == ["unsettled", "fell_back"]


def test_stalled_and_timeout(sched):
    v = run(sched, theta=_held(sched, late=99.0))
    # the last gain reached within stall_deg below 45 deg, the plan takes 11 ms per 0.5 deg there
    assert v["reason"] == "stalled" and 1.0 + CFG.stall_time < v["time_of_failure"] <= 1.0 + CFG.stall_time + 0.013
    # the plan's own hold at 85.3 deg (3.5 s, from 2.2 s) is no stall: the time limit comes first
    v = run(sched, t_max=3.0)
    assert (
        v["reason"] == "timeout"
        and v["time_of_failure"] == pytest.approx(3.0, abs=DT)
        and v["events"][0]["kind"] == "timeout"
    )


def _expect(v: dict, reason: str | None, misses: list[str] = ()) -> None:
    """reason None: pivoted with these misses; else not pivoted for that reason."""
    assert v["reason"] == reason, v["events"]
    assert v["pivoted"] == (reason is None) and (v["settled_at"] is None) == (reason is not None)
    assert v["misses"] == (list(misses) if reason is None else [])
    assert v["as_planned"] == (reason is None and not misses)


def _creep(sched, rate_deg: float, t0: float = 1.0, late: float = 4.0):
    """theta on the plan to t0, then creeping at rate_deg per s until the plan `late` s late overtakes it."""
    plan, behind = on_plan(sched), on_plan(sched, late)
    return lambda t: plan(t) if t < t0 else max(plan(t0) + RAD(rate_deg) * (t - t0), behind(t))


def _min_loss_cases():
    """A contact absent (or a condition held) for 3 steps less / more than min_loss."""
    n = round(CFG.min_loss / DT)
    for steps, outside in ((n - 3, False), (n + 3, True)):
        span = (1.0, 1.0 + (steps - 0.5) * DT)
        for name in ("wall", "floor", "finger"):
            yield f"min_loss {name} {steps} steps", during(*span, **{name: False}), f"{name}_lost" if outside else None
        yield (
            f"min_loss slip {steps} steps",
            during(*span, p_y=lambda s: s.p_y + 0.005),
            "finger_slipped" if outside else None,
        )


CF = 0.01  # relative step across a threshold
EDGES = [
    *_min_loss_cases(),
    # slip_tolerance both ways, at 14 mm (0.5 to 1 s)
    ("slip up inside", during(0.5, 1.0, p_y=lambda s: s.p_y + TOL - 1e-4), None),
    ("slip up outside", during(0.5, 1.0, p_y=lambda s: s.p_y + TOL + 1e-4), "finger_slipped"),
    ("slip down inside", during(0.5, 1.0, p_y=lambda s: s.p_y - TOL + 1e-4), None),
    ("slip down outside", during(0.5, 1.0, p_y=lambda s: s.p_y - TOL - 1e-4), "finger_slipped"),
    # the edge margin: a plan at the face's edge is followed EDGE inside it, and slip is measured from there
    (
        "edge low inside",
        during(0.5, 1.0, planned=lambda s: replace(s.planned, p_y=0.0, p_y_span=(0.0, 0.0)), p_y=EDGE + TOL - 1e-4),
        None,
    ),
    (
        "edge low outside",
        during(0.5, 1.0, planned=lambda s: replace(s.planned, p_y=0.0, p_y_span=(0.0, 0.0)), p_y=EDGE + TOL + 1e-4),
        "finger_slipped",
    ),
    (
        "edge high inside",
        during(
            0.5,
            1.0,
            planned=lambda s: replace(s.planned, p_y=0.02, p_y_span=(0.02, 0.02)),
            p_y=0.02 - EDGE - TOL + 1e-4,
        ),
        None,
    ),
    (
        "edge high outside",
        during(
            0.5,
            1.0,
            planned=lambda s: replace(s.planned, p_y=0.02, p_y_span=(0.02, 0.02)),
            p_y=0.02 - EDGE - TOL - 1e-4,
        ),
        "finger_slipped",
    ),
    # the finger off the face: 1 mm off its plane, 0.5 mm past its edges
    ("off face x inside", during(*WINDOW, x_off=0.0009), None),
    ("off face x outside", during(*WINDOW, x_off=-0.0011), "finger_off_face"),
    ("off face y inside", during(2.5, 99.0, p_y=-0.0004), None),  # the reference 3 mm: 3.4 mm below, no slip
    ("off face y outside", during(2.5, 99.0, p_y=-0.0006), "finger_off_face"),
    # tumble_deg: tilt, and theta past the goal (in the hold)
    ("tilt inside", during(1.0, 1.1, tilt=RAD(CFG.tumble_deg * (1 - CF))), None),
    ("tilt outside", during(1.0, 1.1, tilt=RAD(CFG.tumble_deg * (1 + CF))), "tumbled"),
    ("past goal inside", during(6.0, 99.0, theta=RAD(90 + CFG.tumble_deg * (1 - CF))), None),
    ("past goal outside", during(6.0, 99.0, theta=RAD(90 + CFG.tumble_deg * (1 + CF))), "tumbled"),
    # goal_tolerance_deg: in the hold, theta just inside or outside the band
    ("band in the hold inside", during(6.1, 99.0, theta=RAD(90 - CFG.goal_tolerance_deg * (1 - CF))), None),
    ("band in the hold outside", during(6.1, 99.0, theta=RAD(90 - CFG.goal_tolerance_deg * (1 + CF))), "unsettled"),
    # in the hold only the wall and floor contacts count
    ("finger off in the hold", during(6.0, 99.0, finger=False), None),
]


@pytest.mark.parametrize("case, change, reason", EDGES, ids=[c[0] for c in EDGES])
def test_threshold_edges(sched, case, change, reason):
    _expect(run(sched, change), reason)


THETA_EDGES = [
    # fall_deg: a dip below theta_max
    (
        "fall inside",
        lambda s: _dip(s, CFG.fall_deg * (1 - CF)),
        None,
        [],
    ),  # the dip leaves it 0.2 s late: within tolerance
    ("fall outside", lambda s: _dip(s, CFG.fall_deg * (1 + CF)), "fell_back", []),
    # stall_time: theta held at 45 deg (plan time 1 s) for less or more than stall_time, then the plan that late
    ("stall_time inside", lambda s: _held(s, late=CFG.stall_time - 0.05), None, ["timeline"]),
    ("stall_time outside", lambda s: _held(s, late=CFG.stall_time + 0.05), "stalled", []),
    # stall_deg: creeping a little faster or slower than stall_deg per stall_time
    ("stall_deg inside", lambda s: _creep(s, 1.05 * CFG.stall_deg / CFG.stall_time), None, ["timeline"]),
    ("stall_deg outside", lambda s: _creep(s, 0.95 * CFG.stall_deg / CFG.stall_time), "stalled", []),
    # goal_tolerance_deg: the highest angle just inside or outside the band
    ("goal band inside", lambda s: lambda t: min(on_plan(s)(t), RAD(90 - CFG.goal_tolerance_deg * (1 - CF))), None, []),
    (
        "goal band outside",
        lambda s: lambda t: min(on_plan(s)(t), RAD(90 - CFG.goal_tolerance_deg * (1 + CF))),
        "stalled",
        [],
    ),
]


@pytest.mark.parametrize("case, theta, reason, misses", THETA_EDGES, ids=[c[0] for c in THETA_EDGES])
def test_threshold_edges_of_the_angle(sched, case, theta, reason, misses):
    _expect(run(sched, theta=theta(sched)), reason, misses)


@pytest.mark.parametrize(
    "factor", [0.98, 1.02, -0.98, -1.02], ids=["lag inside", "lag outside", "lead inside", "lead outside"]
)
def test_timeline_edges(sched, factor):
    """The plan's own timeline, late (lag) or early (lead) by just less or more than the tolerance."""
    delay = factor * CFG.timeline_tolerance
    v = run(sched, theta=on_plan(sched, delay))
    _expect(v, None, ["timeline"] if abs(factor) > 1 else [])
    assert v["timeline"]["max_lag"] == pytest.approx(max(delay, 0.0), abs=1e-6)
    assert v["timeline"]["max_lead"] == pytest.approx(max(-delay, 0.0), abs=1e-6)
    assert v["timeline"]["within_tolerance"] == (abs(factor) < 1)


def test_hold_time_edge(sched, clean):
    """Leaving the band 3 steps before the hold ends: unsettled; the hold ends first: pivoted."""
    end = clean["time_to_goal"] + CFG.hold_time
    v = run(sched, during(end - 3 * DT, 99.0, theta=RAD(86.0)))
    _expect(v, "unsettled")
    assert v["time_of_failure"] == pytest.approx(end - 3 * DT, abs=DT / 2) and v["settled_at"] is None
    v = run(sched, during(end + DT, 99.0, theta=RAD(86.0)))
    _expect(v, None)
    assert v["settled_at"] == pytest.approx(end, abs=DT / 2)


UNFILTERED = Judge(filter_tau=1e-9)  # the measured force is the filtered one: errors are what a case adds


def _rms_planned(sched) -> float:
    """RMS of the planned finger force's norm over the window: t = 0 (first contact) to the first
    step in the goal band, inclusive."""
    theta, goal, sq, k = on_plan(sched), band(sched), [], 0
    while True:
        th = theta(k * DT)
        sq.append(float(np.hypot(*sched.at(th).f_P)) ** 2)
        if th >= goal:
            return math.sqrt(sum(sq) / len(sq))
        k += 1


def _offset(e: float):
    return during(0.0, 99.0, finger_force=lambda s: (s.planned.f_P[0] + e, s.planned.f_P[1]))


@pytest.mark.parametrize("factor, misses", [(1 - CF, []), (1 + CF, ["force_rms"])])
def test_force_rms_edge(sched, factor, misses):
    e = factor * CFG.force_rms_tolerance * _rms_planned(sched)
    v = run(sched, _offset(e), cfg=UNFILTERED)
    _expect(v, None, misses)
    ff = v["finger_force"]
    assert ff["rms_error"] == pytest.approx(e, rel=1e-9) and ff["rms_relative"] == pytest.approx(
        factor * CFG.force_rms_tolerance, rel=1e-9
    )
    assert ff["within_tolerance"] == (not misses)


@pytest.mark.parametrize("factor, misses", [(1 - CF, []), (1 + CF, ["force_peak"])])
def test_force_peak_edge(sched, clean, factor, misses):
    e = factor * CFG.force_peak_tolerance
    spike = during(1.0, 1.0 + DT / 2, finger_force=lambda s: (s.planned.f_P[0] + e, s.planned.f_P[1]))
    after = during(clean["time_to_goal"] + DT / 2, 99.0, finger_force=(50.0, 50.0))  # in the hold: outside the window
    v = run(sched, lambda s: (spike(s), after(s)), cfg=UNFILTERED)
    _expect(v, None, misses)
    assert v["finger_force"]["peak_error"] == pytest.approx(e, rel=1e-9)


def test_every_miss_in_order(sched):
    late = on_plan(sched, 0.6)
    v = run(sched, _offset(1.6), theta=late, cfg=UNFILTERED)
    _expect(v, None, ["force_rms", "force_peak", "timeline"])


def test_the_drive_is_measured_from_first_contact_to_the_goal_band(sched, clean):
    t_goal = clean["time_to_goal"]
    before = during(0.0, 0.01, finger=False, drive=(300.0, 400.0))  # no finger contact yet: not counted
    inside = during(0.01, t_goal + DT / 2, drive=(3.0, 4.0))  # up to the first step in the band, inclusive
    hold = during(t_goal + DT / 2, 99.0, drive=(30.0, 40.0))  # the hold: not counted
    v = run(sched, lambda s: (before(s), inside(s), hold(s)))
    _expect(v, None)
    assert v["drive"]["rms"] == pytest.approx(5.0, rel=1e-12) and v["drive"]["peak"] == pytest.approx(5.0, rel=1e-12)


def test_the_edge_margin_is_at_most_half_the_face(sched):
    """edge_margin beyond w_F / 2: the reference is the face's middle (10 mm), whatever the plan's p_y."""
    at_edge = {"planned": lambda s: replace(s.planned, p_y=0.0, p_y_span=(0.0, 0.0))}
    _expect(run(sched, during(0.5, 1.0, **at_edge, p_y=0.01 + TOL - 1e-4), edge=0.05), None)
    _expect(run(sched, during(0.5, 1.0, **at_edge, p_y=0.01 + TOL + 1e-4), edge=0.05), "finger_slipped")
