"""Multi-start: solve one spec from each start of the solver profile, keep the best certified plan.

The starts (`SolverProfile.starts`: the benchmark plan, quasi-static sweeps with other finger
positions and angle schedules) are deterministic, so the same spec and profile always give the
same plan. They run in processes, one per start up to the cores this process may use (a batch
worker, itself one core, sets ``PIVOTSPEC_START_WORKERS=1`` and runs them one after the other in
its own process). A start counts when its solve is certified by the MPEC engine (status
``optimal``: every constraint, bound and complementarity pair of the original model within the
profile's tolerances); among those the plan with the best objective of its own problem wins,
computed from the plan's closed-form margins (t+ + alpha t- of the planned kind, eq. 17) or, for
the benchmark (13), the smallest tracking cost; a later start replaces an earlier one only if it is better by more than
`IMPROVEMENT` (relative), so solver noise never decides. Every start's
outcome is recorded in the kept plan's ``starts`` (docs/plan-format.md). The first start's plan
is among the candidates, so the kept plan is never worse than it.

Each start is solved by the pipeline's own chain (`pivotspec.pipeline.solving.solve_start`): this
module schedules, ranks and records.
"""

from __future__ import annotations

import multiprocessing
import os
import time
from concurrent.futures import ProcessPoolExecutor

from pivotspec import interrupt
from pivotspec.model import Plan, StartOutcome, uncertainty_set
from pivotspec.solve.profiles import SolverProfile, Start
from pivotspec.spec import Spec

#: environment variable that fixes the number of start processes (a batch worker sets 1)
WORKERS_ENV = "PIVOTSPEC_START_WORKERS"


def start_workers(profile: SolverProfile) -> int:
    """Processes for the profile's starts: the environment's, else the profile's, else one per
    start up to the cores this process may run on."""
    if os.environ.get(WORKERS_ENV):
        return max(1, int(os.environ[WORKERS_ENV]))
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    return max(1, min(len(profile.starts), profile.start_workers or cores))


def score(plan: Plan) -> float | None:
    """The plan's objective in its own problem's sense, larger is better; None if the plan is not
    certified by its solve or a margin it maximises is undefined."""
    if plan.status != "optimal":
        return None
    kind = plan.spec["robustness"]["uncertainty"]
    if kind == "none":
        return -plan.mpec["objective"]
    plus, minus = (plan.margins.worst[m.field].value for m in uncertainty_set(kind).margins)
    if plus is None or minus is None:
        return None
    return plus + plan.spec["robustness"]["alpha"] * minus


#: relative gain a later start needs to replace an earlier one: starts that reach the same local
#: optimum differ by solver noise (1e-10 relative on the shipped specs), never a reason to switch
IMPROVEMENT = 1e-6


def _best(scores: list[float | None], values: list[float | None]) -> int:
    """Index of the kept start: the first certified one, replaced only by a clearly better one, or
    by one as good whose selection value (docs/selection.md: the (13a) cost, lower is better) is
    lower by more than `IMPROVEMENT` relative: the best canonical plan among the starts."""
    best, top = None, 0.0  # the kept start and its score
    for i, s in enumerate(scores):
        if s is None:
            continue
        if (
            best is None
            or s > top + IMPROVEMENT * abs(top)
            or s >= top - IMPROVEMENT * abs(top)
            and _lower(values[i], values[best])
        ):
            best, top = i, s
    return 0 if best is None else best


def _lower(value: float | None, than: float | None) -> bool:
    return value is not None and than is not None and value < than - IMPROVEMENT * abs(than)


def _timed(spec: Spec, profile: SolverProfile, start: Start, time_limit: float | None) -> tuple[Plan, float]:
    from .solving import solve_start  # solving imports this module on a multi-start profile

    begin = time.perf_counter()
    plan = solve_start(spec, profile, start, time_limit)
    return plan, time.perf_counter() - begin


def _outcome(start: Start, plan: Plan, wall: float, kept: bool) -> StartOutcome:
    return StartOutcome(
        start=start.name,
        status=plan.status,
        message=plan.message,
        objective=plan.mpec.get("objective"),
        score=score(plan),
        margins={name: w.value for name, w in plan.margins.worst.items()},
        iterations=plan.solver.get("iterations", 0),
        time=wall,
        kept=kept,
    )


def solve_starts(spec: Spec, prof: SolverProfile, time_limit: float | None) -> Plan:
    """The best certified plan over `prof.starts` (else the first start's plan, with its status),
    with every start's outcome in its `starts` field."""
    workers = start_workers(prof)
    if workers == 1:  # one after the other: each start gets what remains of the time limit
        begin, results = time.perf_counter(), []
        for start in prof.starts:
            left = None if time_limit is None else max(time_limit - (time.perf_counter() - begin), 1e-2)
            results.append(_timed(spec, prof, start, left))
    else:
        results = _in_processes([(spec, prof, s, time_limit) for s in prof.starts], workers)
    scores = [score(plan) for plan, _ in results]
    ranked = [i for i, s in enumerate(scores) if s is not None]
    best = _best(scores, [plan.selection.value if plan.selection else None for plan, _ in results])
    outcomes = [_outcome(s, plan, wall, i == best) for i, (s, (plan, wall)) in enumerate(zip(prof.starts, results))]
    plan = results[best][0]
    note = f"kept start {prof.starts[best].name} ({len(ranked)} of {len(prof.starts)} starts certified)"
    return plan.model_copy(update={"starts": outcomes, "message": f"{plan.message}; {note}"})


def _in_processes(args: list[tuple], workers: int) -> list[tuple[Plan, float]]:
    """Every start in a pool of fresh (spawned) processes, results in the starts' order; on any
    interruption the pool's processes are stopped before it propagates."""
    pool = ProcessPoolExecutor(
        max_workers=workers, mp_context=multiprocessing.get_context("spawn"), initializer=interrupt.fork_by_default
    )
    try:
        futures = [pool.submit(_timed, *a) for a in args]
        results = [f.result() for f in futures]
    except BaseException:
        for proc in list(getattr(pool, "_processes", {}).values()):
            proc.terminate()
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
    return results
