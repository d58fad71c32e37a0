"""Sweeps that re-solve: one compiled Planner per problem structure in a batch solver process.

The variants of a mass sweep differ only in data that a `pivotspec.pipeline.Planner` holds as
bounds of its compiled NLP (mass, the three frictions, the caps), so a solver process keeps one
Planner per `Planner.structure` and re-solves it per variant instead of compiling the variant again
(issue 27, part 4). A variant of another structure (horizon, uncertainty, reformulation, profile...)
gets its own Planner. A variant goes through today's path (`pipeline.solving.solve_spec`) instead, its run.json
saying why, where a Planner cannot express it (a multi-start or benchmark-start profile, a joint
box, the lexicographic objective), or where its re-solve raises or does not end optimal. (The
mass-robust margins are scaled by |m g|: the Planner rescales its NLP to each variant's mass,
`pipeline.planner.margin_unit`, as a fresh compile scales it.)

A re-solve is warm: from the last optimal solve of the same Planner in this process (the final
relaxation only), where no datum moved by more than WARM_STEP since; the first of a structure (and
one across a larger step) is cold (the quasi-static sweep and the whole homotopy,
as a fresh compile-solve). Cold re-solves save only the compile, and were no faster than a fresh
process; warm ones were 15x faster on the gear-1 mass sweep, and on the sweeps measured moved the
plan from its fresh compile-solve about as far as the cold ones (docs/mpc.md, "Sweeps that re-solve").

Every run directory is written as `planning.run` writes it (spec.yaml, plan.json, certificate.json,
run.json; atomically), and every plan is checked by the certificate as before; run.json also says
how the plan was solved: `planner` (COMPILED, REUSED or FALLBACK) and `planner_reason`.
"""

from __future__ import annotations

import time
import traceback
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from pivotspec.compile.data import data_values
from pivotspec.model import Plan, problem_from_spec
from pivotspec.planning import write_solved
from pivotspec.rundir import run_path
from pivotspec.solve import SolverProfile, load_profile
from pivotspec.spec import Spec

if TYPE_CHECKING:  # for the annotations; kept_planner imports the Planner where it builds one
    from pivotspec.pipeline import Planner, Replan

COMPILED = "compiled"  # this variant compiled the Planner's NLP
REUSED = "reused"  # re-solved on a Planner that an earlier variant of this solver process compiled
FALLBACK = "fallback"  # solved by today's path (pipeline.solving.solve_spec); `planner_reason` says why

# Planners kept per solver process, the least recently used dropped first: each holds its compiled
# stages (Pyomo models, NLs, CasADi functions), and the driver submits a sweep's variants of one
# structure one after another (longest first, input order within), so two serve a mass x
# uncertainty sweep; a batch of many distinct specs does not pile them up.
KEPT = 2


#: the largest relative change of a datum (mass, a friction, a cap) across which a re-solve starts
#: warm: a warm re-solve is a local method from the last variant's optimum at the final relaxation.
#: On gear 1 a Planner warm from 110 g landed at 170 g (+55 %) on another optimum (t+ 0.303 N against
#: the fresh plan's 0.536 N) that failed its check (the selection's KKT); 2 g steps, 110 -> 140 g and
#: 100 -> 170 g landed on the fresh plans. Farther variants re-solve cold on the same Planner.
WARM_STEP = 0.1


@dataclass
class Kept:
    """A solver process's Planner of one structure, its last optimal solve (the next variant's warm
    start) and that solve's data (`compile.data.data_values`)."""

    planner: Planner
    last: Replan | None = None  # None: the next solve is cold
    data: dict = field(default_factory=dict)

    def warm_for(self, data: dict[str, float]):
        """The warm start for a variant with these data: the last solve, if no datum moved by more than WARM_STEP."""
        if self.last is None or data.keys() != self.data.keys():
            return None
        step = max(
            (abs(v - self.data[k]) / max(abs(v), abs(self.data[k]), 1e-12) for k, v in data.items()), default=0.0
        )
        return self.last if step <= WARM_STEP else None


_planners: OrderedDict[tuple, Kept] = OrderedDict()  # Planner.structure -> this process's Kept


@dataclass
class Solution:
    """A variant's plan, the wall time that made it [s], and how (`planner`: COMPILED, REUSED or FALLBACK)."""

    plan: Plan
    wall_time: float
    planner: str
    reason: str = ""  # why FALLBACK; empty otherwise


def kept_planner(spec: Spec, profile: SolverProfile) -> Kept:
    """This process's Planner for `spec`'s structure and `profile` (kept, or a new one kept from now on).
    Raises ValueError where a Planner cannot express the spec (the message says why)."""
    from pivotspec.pipeline import Planner

    fresh = Planner(spec, profile)  # compiles at its first solve: building one only to read its key is cheap
    kept = _planners.get(fresh.structure)
    if kept is None:
        kept = _planners[fresh.structure] = Kept(fresh)
        while len(_planners) > KEPT:
            _planners.popitem(last=False)
        return kept
    _planners.move_to_end(fresh.structure)
    return kept


def solve_variant(spec: Spec, profile: SolverProfile, time_limit: float | None = None, sweep: bool = True) -> Solution:
    """The plan of one variant: re-solved on this process's Planner of its structure (warm from the
    last variant it solved), else by today's path; a spec that is no `sweep` variant always by
    today's path (it has no other variant to share a Planner with, and a fresh compile-solve is
    faster than a Planner's first solve: 1.4 s against 2.1 s for peg1-bilevel-mass in one process).

    `time_limit` [s] bounds the wall time of the variant's solves (the batch's --timeout); a
    fallback after a re-solve gets what remains of it.
    """
    begin = time.perf_counter()
    if not sweep:
        return _fallback(spec, profile, time_limit, begin, "no sweep variant: no other variant shares its Planner")
    try:
        kept = kept_planner(spec, profile)
    except ValueError as exc:
        return _fallback(spec, profile, time_limit, begin, f"the Planner cannot express it: {exc}")
    builds = kept.planner.builds
    data = data_values(problem_from_spec(spec))
    try:
        replan = kept.planner.solve(spec=spec, warm=kept.warm_for(data), time_limit=time_limit)
    except Exception as exc:  # noqa: BLE001 - a Planner's bug costs the variant a second solve, not its row
        traceback.print_exc()
        _planners.pop(kept.planner.structure, None)  # its compiled state is not to be trusted for the next variant
        return _fallback(spec, profile, time_limit, begin, f"the Planner raised {type(exc).__name__}: {exc}")
    kept.last, kept.data = (replan, data) if replan.ok else (None, {})
    if not replan.ok:  # today's path writes the failed solve's last iterate, which a Replan does not hold
        return _fallback(
            spec, profile, time_limit, begin, f"the Planner's solve ended {replan.status}: {replan.message}"
        )
    assert replan.plan is not None  # an ok Replan holds its plan
    return Solution(replan.plan, time.perf_counter() - begin, COMPILED if kept.planner.builds > builds else REUSED)


def _fallback(spec: Spec, profile: SolverProfile, time_limit: float | None, begin: float, reason: str) -> Solution:
    """Today's path for one variant, with what remains of `time_limit` (s since `begin`)."""
    from pivotspec.pipeline.solving import solve_spec

    left = None if time_limit is None else max(time_limit - (time.perf_counter() - begin), 1e-2)
    solved = solve_spec(spec, profile, left)
    return Solution(solved.plan, time.perf_counter() - begin, FALLBACK, reason)


def run_variant(spec: Spec, profile: str, out: Path, time_limit: float | None = None, sweep: bool = True) -> Path:
    """Solve, check and write one variant's run directory `out/<run key>` with the solver profile
    named `profile`, read once here (`sweep`: see `solve_variant`); return where it went."""
    prof = load_profile(profile)
    return write_variant(spec, profile, prof, out, solve_variant(spec, prof, time_limit, sweep))


def write_variant(spec: Spec, profile: str, prof: SolverProfile, out: Path, solution: Solution) -> Path:
    """Check a variant's plan with the profile `prof` (named `profile`: the run key's) and write its
    run directory as `planning.run` does, run.json also with `planner` and `planner_reason`; return
    where it went (`rundir.write_run`: atomic)."""
    from pivotspec.check import certify_plan  # CVXPY and the LP solvers load with the first check

    return write_solved(run_path(spec, profile, out), spec, profile, solution.plan, certify_plan(solution.plan, prof),
                            solution.wall_time, planner=solution.planner, planner_reason=solution.reason)  # fmt: skip
