"""Strategies: a warm-started relaxation homotopy (eps_start -> eps_end) or one direct solve.

Both are just a list of eps values run on one compiled engine; ``run_stages`` stops early on
infeasibility (the relaxed feasible sets shrink with eps, so no later stage can be feasible) and
on the time limit. It keeps a snapshot of every successful stage's point, so that the solve can
fall back to the last one that certifies when a later stage fails (``solve_mpec``).
"""

from __future__ import annotations

import logging
import time

from .engines import Outcome, StageRecord

log = logging.getLogger(__name__)


Kept = list[tuple[StageRecord, object]]  # (successful stage, engine snapshot of its point), in order


def run_stages(
    engine,
    stages: list[float],
    time_limit: float,
    polish: bool = False,
    stage_iter_limit: int | None = None,
    polish_iter_limit: int | None = None,
) -> tuple[list[StageRecord], Outcome, Kept]:
    """Run ``engine.run_stage`` for every eps; return the history, the final outcome and the
    snapshots of the successful stages.

    With ``polish`` the last stage is optional: if it does not succeed, the engine goes back to
    the previous stage's point and that stage's outcome stands. ``stage_iter_limit`` caps the
    IPOPT iterations of every stage before the eps_end stage, ``polish_iter_limit`` those of the
    polish (``Schedule``).

    A stage that merely fails (iteration limit, restoration failure) does not stop the homotopy:
    the next, tighter stage starts from its iterate, and the last stage's outcome decides.
    IPOPT gets the whole time limit per stage (its option is fixed when the solver is built), so
    the limit is also checked between stages.
    """
    history: list[StageRecord] = []
    kept: Kept = []
    deadline = time.perf_counter() + time_limit
    last_eps = len(stages) - (2 if polish else 1)  # the eps_end stage: never capped
    for i, eps in enumerate(stages):
        if time.perf_counter() > deadline:
            return history, "time_limit", kept
        log.info("IPOPT stage %d/%d: eps=%g", i + 1, len(stages), eps)
        if polish and i == len(stages) - 1 and history:
            return history, _polish(engine, eps, history, kept, polish_iter_limit), kept
        record = engine.run_stage(eps, stage_iter_limit if i < last_eps else None)
        history.append(record)
        if record.outcome == "success":
            kept.append((record, engine.snapshot()))
        if record.outcome in ("infeasible", "time_limit"):
            return history, record.outcome, kept
    outcome = history[-1].outcome if history else "failed"
    if outcome == "success" and time.perf_counter() > deadline:
        outcome = "time_limit"
    return history, outcome, kept


def _polish(engine, eps: float, history: list[StageRecord], kept: Kept, iter_limit: int | None = None) -> Outcome:
    """Try the final stage (in at most ``iter_limit`` iterations); keep the previous point unless it succeeds."""
    previous = history[-1].outcome
    if previous != "success":
        return previous
    state = engine.snapshot()
    record = engine.run_stage(eps, iter_limit)
    history.append(record)
    if record.outcome != "success":
        engine.restore(state)
        record.outcome = "failed"
        record.return_status += " (polish dropped)"
        return previous
    kept.append((record, engine.snapshot()))
    return "success"
