"""A spec solved by the chain of stages (pipeline/stages.py), from one start or from each of a
multi-start profile's (pipeline/multistart.py)."""

from __future__ import annotations

import time
from dataclasses import dataclass

from pivotspec.model import Plan, Problem, problem_from_spec
from pivotspec.solve import SolverProfile, load_profile
from pivotspec.solve.mpec import MPECResult
from pivotspec.solve.profiles import Start
from pivotspec.spec import Spec, with_defaults

from .stages import chain_plan, solve_chain


@dataclass
class Solved:
    """A plan with the MPEC results behind it: `stages` is (name, problem, result) per solve (empty
    after a multi-start, whose starts may run in other processes: `plan.starts` records them)."""

    plan: Plan
    problem: Problem
    stages: list[tuple[str, Problem, MPECResult]]
    wall_time: float


def solve_spec(
    spec: Spec, profile: str | SolverProfile | None = None, time_limit: float | None = None, start: Start | None = None
) -> Solved:
    """Compile and solve a resolved spec into a Plan; a failed solve is a Plan with its status.

    The stages (pivotspec.pipeline.stages) run in a chain: [benchmark] -> bilevel -> [lexicographic]
    -> [selection]. `time_limit` (s) bounds the wall time of all solves together (batch timeouts):
    each IPOPT solve gets what remains of it, and a solve that runs out is a Plan with status
    `time_limit`. A profile with two or more `starts` solves from each (`pivotspec.pipeline.multistart`);
    `start` solves from that one start only (None: the profile's `start`). The profile is resolved
    here, once.
    """
    begin = time.perf_counter()
    prob = problem_from_spec(spec)
    prof = load_profile(profile or spec.solver)
    if start is None and len(prof.starts) > 1:
        from .multistart import solve_starts

        return Solved(solve_starts(spec, prof, time_limit), prob, [], time.perf_counter() - begin)
    chain = solve_chain(prob, prof, start or prof.start, None if time_limit is None else begin + time_limit)
    plan = chain_plan(chain, with_defaults(spec).model_dump(mode="json"))
    return Solved(
        plan, prob, [(r.name, r.compiled.problem, r.result) for r in chain.results], time.perf_counter() - begin
    )


def solve_start(spec: Spec, profile: SolverProfile, start: Start, time_limit: float | None) -> Plan:
    """The plan of one start (a multi-start's unit of work, run in its own process)."""
    return solve_spec(spec, profile, time_limit, start).plan
