"""Strategies: a warm-started relaxation homotopy (eps_start -> eps_end) or one direct solve.

Both are just a list of eps values run on one compiled engine; ``run_stages`` stops early on
infeasibility (the relaxed feasible sets shrink with eps, so no later stage can be feasible) and
on the time limit.
"""

from __future__ import annotations

import logging
import time

from .engines import Outcome, StageRecord

log = logging.getLogger(__name__)


def run_stages(
    engine, stages: list[float], time_limit: float, polish: bool = False
) -> tuple[list[StageRecord], Outcome]:
    """Run ``engine.run_stage`` for every eps; return the history and the final outcome.

    With ``polish`` the last stage is optional: if it does not succeed, the engine goes back to
    the previous stage's point and that stage's outcome stands.

    A stage that merely fails (iteration limit, restoration failure) does not stop the homotopy:
    the next, tighter stage starts from its iterate, and the last stage's outcome decides.
    IPOPT gets the whole time limit per stage (its option is fixed when the solver is built), so
    the limit is also checked between stages.
    """
    history: list[StageRecord] = []
    deadline = time.perf_counter() + time_limit
    for i, eps in enumerate(stages):
        if time.perf_counter() > deadline:
            return history, "time_limit"
        log.info("IPOPT stage %d/%d: eps=%g", i + 1, len(stages), eps)
        if polish and i == len(stages) - 1 and history:
            return history, _polish(engine, eps, history)
        record = engine.run_stage(eps)
        history.append(record)
        if record.outcome in ("infeasible", "time_limit"):
            return history, record.outcome
    outcome = history[-1].outcome if history else "failed"
    if outcome == "success" and time.perf_counter() > deadline:
        outcome = "time_limit"
    return history, outcome


def _polish(engine, eps: float, history: list[StageRecord]) -> Outcome:
    """Try the final stage; keep the previous point unless it succeeds."""
    previous = history[-1].outcome
    if previous != "success":
        return previous
    state = engine.snapshot()
    record = engine.run_stage(eps)
    history.append(record)
    if record.outcome != "success":
        engine.restore(state)
        record.outcome = "failed"
        record.return_status += " (polish dropped)"
        return previous
    return "success"
