"""Robust MPC in the replay (issue 27, docs/mpc.md): re-solve the plan's own problem from the
measured state every control period, and let the open loop's FingerController track the new plan.

Every `period` s of simulated time (default: the plan's dt), until the part reaches the judge's goal
band, the controller measures the part's angle theta and the finger's position p_y on the far face,
and re-solves the plan's problem (same formulation and uncertainty set; `Planner.for_mpc`: the
aligned form, the mpc solver profile, no selection stage) with
`Planner.solve(PlanState(theta, p_y, knot), warm=last)`: a shrinking horizon that ends at the plan's
end knot N. The start knot is chosen from progress, not from the clock (`start_knot`). The new plan
is followed from its start knot on, on its own timeline (knot k at k dt, the clock of the given
plan): a part that lags keeps the impedance's pull toward the timeline (docs/mpc.md measures the
alternative, the new plan's start knot moved to the measurement time, which discards that pull
at every re-plan and stalls the part).

Latency `measured`: the new plan takes effect once its measured solve time (the whole call, Python
included) has passed in simulated time; the simulation runs the previous plan meanwhile, and, one
solver running one solve at a time, a period that starts while a solve still runs starts no
re-plan. Latency `0`: the simulation waits for the solve (deterministic per seed). A re-solve that
fails, or (with measured latency) takes longer than the period, keeps the previous plan; every
re-plan is recorded. Each re-solve is warm-started from the last one that succeeded (applied or
overrun: its point exists once it has finished).

The Planner (pivotspec.pipeline, which imports the solver stack) is imported only when a trial runs
with MPC, and built once per process and plan (`planner_for`): trials of one plan in one worker
share its compiled NLP.
"""

from __future__ import annotations

import math
import statistics
import time
from collections import OrderedDict
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING

import numpy as np

from pivotspec.model import Plan, Problem

from .control import FingerController
from .scene import PartState
from .schedule import PlanSchedule

if TYPE_CHECKING:  # the solver stack is imported only when a trial re-plans
    from pivotspec.pipeline import Replan

CONTROLS = ("open", "mpc")
LATENCIES = ("measured", "0")
#: Planners kept per process (least recently used goes): a study's worker replays one plan's trials in a row
CACHE_SIZE = 4
_PLANNERS: OrderedDict[str, tuple] = OrderedDict()


@dataclass(frozen=True)
class MpcSettings:
    """How the MPC controller re-plans: the control period [s] (None: the plan's dt), the latency
    (`measured`: the plan takes effect after its solve time; `0`: the simulation waits) and IPOPT's
    wall-time limit per re-solve [s] (None: none)."""

    period: float | None = None
    latency: str = "measured"
    time_limit: float | None = None

    def __post_init__(self):
        """ValueError for a latency not in LATENCIES, or a period or time limit that is no number > 0."""
        if self.latency not in LATENCIES:
            raise ValueError(f"--mpc-latency: expected one of {', '.join(LATENCIES)}, got {self.latency!r}")
        for name, value in (("--mpc-period", self.period), ("time limit", self.time_limit)):
            if value is not None and not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name}: expected a number of seconds > 0, got {value}")

    def period_of(self, prob: Problem) -> float:
        """The control period [s]: the given one, or the plan's dt."""
        return prob.dt if self.period is None else self.period

    def check(self, prob: Problem) -> None:
        """ValueError for a period longer than the plan's duration N dt (no re-plan would run)."""
        duration = prob.N * prob.dt
        if self.period_of(prob) > duration + 1e-12:
            raise ValueError(f"--mpc-period: expected at most the plan's duration {duration:g} s, got {self.period} s")


def control_config(settings: MpcSettings | None) -> dict:
    """The controller of a replay as trials.json's config records it."""
    return {"kind": "open"} if settings is None else {"kind": "mpc", **asdict(settings)}


def planner_for(plan_json: str, plan: Plan) -> tuple:
    """(the MPC's Planner of the plan, `Planner.for_mpc`: its own problem in the aligned form, the
    mpc profile, no selection stage; its solve from the plan's own start): built once per process
    and plan; the solve is every trial's first warm start, so a trial's re-plans do not depend on
    which trials the process ran before."""
    if plan_json in _PLANNERS:
        _PLANNERS.move_to_end(plan_json)
    else:
        from pivotspec.pipeline import Planner

        planner = Planner.for_mpc(plan)
        base = planner.solve()
        planner.compile_certificates()  # before the trial: the first re-plan's time is a solve's, not a compile's
        _PLANNERS[plan_json] = (planner, base if base.ok else None)
        while len(_PLANNERS) > CACHE_SIZE:
            _PLANNERS.popitem(last=False)
    return _PLANNERS[plan_json]


def face_p_y(prob: Problem, part: PartState, tip_pos: np.ndarray) -> float:
    """The finger's position on the far face [m], from its bottom edge (the plan's p_y): the
    fingertip centre's y_B - y_F. A sphere touching the flat face touches it at that y_B, and the
    value stays defined when the finger is off the face."""
    return part.to_body(tip_pos)[1] - prob.geom.y_F


def knot_at_angle(schedule: PlanSchedule, theta: float) -> int:
    """The whole knot at or before the point where the followed plan first reaches the measured
    angle theta [rad]."""
    return math.floor(schedule.first_knot_at(theta) + 1e-9)


def start_knot(at_angle: int, prob: Problem, theta: float) -> int:
    """The knot a re-plan starts from: `at_angle` (knot_at_angle), at most the last knot from which
    the remaining intervals can still turn to the goal at omega_max. A part that lags its timeline
    re-plans from its progress, not from the clock, so a shrinking horizon with a fixed end knot
    cannot run out of knots."""
    needed = math.ceil(max(prob.theta_goal - theta, 0.0) / (prob.omega_max * prob.dt) - 1e-9)
    return max(0, min(at_angle, prob.N - max(needed, 1)))


def _rounded(x: float | None, digits: int = 6) -> float | None:
    return None if x is None else round(float(x), digits)


class MpcController:
    """Re-plans a trial every period and switches the FingerController `ctrl` to each new plan;
    `replans` holds the trial record's entries (`summary` their figures)."""

    def __init__(self, plan_json: str, plan: Plan, prob: Problem, settings: MpcSettings, ctrl: FingerController):
        self.planner, self.warm = planner_for(plan_json, plan)
        self.prob, self.settings, self.ctrl = prob, settings, ctrl
        self.period = settings.period_of(prob)
        self.next_t = self.period  # knot 0 is the plan's own start: the first re-plan is one period in
        self.pending: tuple[float, PlanSchedule] | None = None  # (simulated time it takes effect [s], its schedule)
        self.replans: list[dict] = []

    def update(self, t: float, part: PartState, tip_pos: np.ndarray, turning: bool) -> dict | None:
        """One step at time t [s], before the controller's command: a pending plan whose latency has
        passed takes effect; while `turning` (the goal band not reached), a due period re-plans.
        Returns that re-plan's record (None: no re-plan this step)."""
        if self.pending is not None and t + 1e-12 >= self.pending[0]:
            self.ctrl.schedule, self.pending = self.pending[1], None
        if not turning or t + 1e-12 < self.next_t:
            return None
        at_angle = knot_at_angle(self.ctrl.schedule, part.theta)
        knot = start_knot(at_angle, self.prob, part.theta)
        if knot > self.prob.N - 2:  # only the goal's interval is left (its angle is the goal): nothing to re-plan
            return None
        entry = self._replan(t, part, tip_pos, at_angle, knot)
        # with measured latency the solver is busy for solve_time: the next re-plan starts at the
        # first period after it finished
        busy = entry["solve_time"] if self.settings.latency == "measured" else 0.0
        self.next_t += self.period * max(1, math.ceil(busy / self.period - 1e-9))
        return entry

    def _solve(self, state) -> Replan:
        """The Planner's re-plan from `state`; a state it cannot pose (its RuntimeError or
        ValueError) is a failed re-plan with status `error` and the exception as its message, so a
        controller that keeps its plan, not a crashed trial."""
        from pivotspec.pipeline import Replan

        begin = time.perf_counter()
        try:
            return self.planner.solve(state, warm=self.warm, time_limit=self.settings.time_limit)
        except (RuntimeError, ValueError) as exc:
            return Replan("error", f"{type(exc).__name__}: {exc}", state, None, time.perf_counter() - begin, 0)

    def _replan(self, t: float, part: PartState, tip_pos: np.ndarray, at_angle: int, knot: int) -> dict:
        """Re-plan from the measured state at start knot `knot` (`at_angle`: knot_at_angle, recorded)."""
        from pivotspec.pipeline import PlanState

        prob, theta, p_y = self.prob, part.theta, face_p_y(self.prob, part, tip_pos)
        # the Planner clips a state outside the plan's bounds into them (a part overshooting its
        # goal, a finger past the face's usable part): replan.state is the state solved from
        replan = self._solve(PlanState(theta, p_y, knot))
        state = replan.state
        measured = self.settings.latency == "measured"
        outcome = (
            "failed" if not replan.ok else "overrun" if measured and replan.solve_time > self.period else "applied"
        )
        effective = None
        if replan.ok:
            self.warm = replan
        if outcome == "applied":
            assert replan.plan is not None  # an ok Replan holds its plan
            schedule = PlanSchedule(replan.plan, prob, first=state.knot)
            effective = t + replan.solve_time if measured else t
            if measured:
                self.pending = (effective, schedule)
            else:
                self.ctrl.schedule = schedule
        entry = {
            "t": round(t, 4),
            "theta_measured": _rounded(theta),
            "p_y_measured": _rounded(p_y),
            "knot_at_angle": at_angle,
            "state": {"theta": _rounded(state.theta), "p_y": _rounded(state.p_y), "knot": state.knot},
            "status": replan.status,
            "message": replan.message,
            "solve_time": _rounded(replan.solve_time),
            "iterations": replan.iterations,
            "t_plus": _rounded(replan.t_plus),
            "t_minus": _rounded(replan.t_minus),
            "outcome": outcome,
            "effective_at": _rounded(effective, 4),
        }
        self.replans.append(entry)
        return entry

    def record(self) -> dict:
        """The trial record's `mpc`: the settings, every re-plan, and their summary."""
        return {
            "settings": asdict(self.settings) | {"period": self.period},
            "replans": self.replans,
            "summary": replan_summary(self.replans),
        }


def replan_summary(replans: list[dict]) -> dict:
    """How many re-plans ran, were applied, failed or overran, how many started before the knot at
    the measured angle (`clipped`: the remaining knots were too few for the remaining angle), and
    their solve times [s] (median, 95th percentile, max; None without re-plans)."""
    times = [r["solve_time"] for r in replans]
    count = {k: sum(r["outcome"] == k for r in replans) for k in ("applied", "failed", "overrun")}
    count["clipped"] = sum(r["state"]["knot"] < r["knot_at_angle"] for r in replans)
    stats: dict[str, float | None] = {"solve_time_median": None, "solve_time_p95": None, "solve_time_max": None}
    if times:
        stats = {
            "solve_time_median": statistics.median(times),
            "solve_time_p95": float(np.percentile(times, 95)),
            "solve_time_max": max(times),
        }
    return {"count": len(replans), **count, **stats}
