"""The stages of a solve as objects, and the chain that composes them (CVXPY's Reduction/Chain).

    [benchmark (13)] -> bilevel (17) -> [lexicographic] -> [selection]      (docs/architecture.md)

A `Stage` builds one MPEC from the problem and what the stages before it left in the `Chain` (its
start, the primary optimum to hold), and says how it is solved; the chain solves each and keeps
its `StageResult`. The plan maps back from the last certified stage (`Chain.plan`). The same stage
objects serve a fresh solve (`solve_chain`: every stage compiled for this problem) and a `Planner`
(pipeline/planner.py: the bilevel and selection stages compiled once, re-solved with new data).
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pivotspec.compile import CompiledMPEC, compile_problem, plan_from_model
from pivotspec.compile.data import DataView
from pivotspec.compile.initial import quasi_static_sweep, trajectory_values, trajectory_vars
from pivotspec.compile.selection import SLACK, build_selection, held_margins, selection_claims, selection_data
from pivotspec.model import Plan, Problem, Selection
from pivotspec.solve import SolverProfile
from pivotspec.solve.mpec import MPECResult, PreparedMPEC
from pivotspec.solve.profiles import Start

from .records import plan_solver_record, versions


@dataclass
class StageResult:
    """One stage's solve: its compiled problem (the map back to a plan) and the MPEC result."""

    name: str
    compiled: CompiledMPEC
    result: MPECResult
    held: dict = field(default_factory=dict)  # what the stage held of the ones before (lexicographic, selection)


@dataclass
class Chain:
    """A solve in progress: the problem, the one resolved profile, the start the primary solve
    begins from (`start`: trajectory arrays, None for the compiler's own sweep) and every stage's
    result so far. `deadline` [perf_counter s] ends all stages together (None: the profile's limit)."""

    problem: Problem
    profile: SolverProfile
    start: dict[str, np.ndarray] | None
    deadline: float | None = None
    results: list[StageResult] = field(default_factory=list)

    @property
    def last(self) -> StageResult | None:
        return self.results[-1] if self.results else None

    def ipopt_limit(self) -> dict:
        """IPOPT's wall-time limit for the next solve: what remains until the deadline, at most the profile's own."""
        if self.deadline is None:
            return {}
        return {"time_limit": max(min(self.profile.time_limit, self.deadline - time.perf_counter()), 1e-2)}


class Stage:
    """One MPEC of the chain. `applies` says whether it runs after the stages so far; `build`
    compiles its model (of a Problem, or of a `DataView` for a Planner); `options` are its
    solver-profile overrides; `in_place` whether its model may be transformed in place."""

    name = ""
    in_place = True

    def applies(self, chain: Chain) -> bool:
        raise NotImplementedError

    def build(self, prob: Problem | DataView, chain: Chain) -> CompiledMPEC:
        raise NotImplementedError

    def options(self, chain: Chain, compiled: CompiledMPEC) -> dict[str, Any]:
        return compiled.solver_overrides

    def held(self, chain: Chain) -> dict:
        """What this stage holds of the stages before it (recorded with its result)."""
        return {}


class Benchmark(Stage):
    """The benchmark (13): the plan of uncertainty `none`, or the start of the bilevel stage (`paper`)."""

    name = "benchmark"

    def applies(self, chain):
        return chain.problem.uncertainty == "none" or chain.start is None

    def build(self, prob, chain):
        start = chain.start
        chain.start = None  # the bilevel stage starts from this plan when it certifies (`Bilevel.build`)
        return compile_problem(
            dataclasses.replace(prob, uncertainty="none") if isinstance(prob, Problem) else prob, start=start
        )


class Bilevel(Stage):
    """The bilevel problem (17) from the chain's start: a sweep, or the certified benchmark plan."""

    name = "bilevel"

    def applies(self, chain):
        return chain.problem.uncertainty != "none"

    def build(self, prob, chain):
        last = chain.last
        if last is not None and last.name == "benchmark":
            chain.start = trajectory_values(last.compiled.trajectory) if last.result.ok else None
        # the lexicographic stage re-solves this model, so it must then stay untransformed
        self.in_place = chain.problem.objective != "lexicographic"
        return compile_problem(prob, start=chain.start)


class Lexicographic(Stage):
    """The secondary margin with the primary held (docs/beyond.md), on the bilevel stage's model."""

    name = "lexicographic"

    def applies(self, chain):
        return chain.problem.objective == "lexicographic" and chain.last is not None and chain.last.result.ok

    def build(self, prob, chain):
        from pivotspec.solve.lexicographic import hold_primary

        compiled = chain.last.compiled
        self._held = hold_primary(compiled.model, chain.problem.primary_fraction, chain.problem.alpha)
        return compiled

    def held(self, chain):
        return {"primary_hold": self._held}


class Select(Stage):
    """The selection stage (docs/selection.md): the plan the spec's criterion picks with the primary
    worst case held, from the primary solve's own start (where the primary plan lands in its optimal
    set is an accident of rounding, its start is not), else from the primary plan."""

    name = "selection"

    def applies(self, chain):
        prob = chain.problem
        return (
            prob.selection != "none" and prob.uncertainty != "none" and chain.last is not None and chain.last.result.ok
        )

    def primary(self, chain) -> dict[str, float]:
        """t+*, t-* of the primary solve, the kind's SI unit."""
        t = chain.last.compiled.robust.t
        return {side: float(t[side].value) for side in ("plus", "minus")}

    def held(self, chain):
        primary = self.primary(chain)
        return {"primary": primary, "held": held_margins(primary["plus"], primary["minus"])}

    def build(self, prob, chain):
        held = self.held(chain)["held"]
        start = trajectory_values(chain.last.compiled.trajectory) if chain.start is None else chain.start
        model = build_selection(prob, start, held)
        return CompiledMPEC(model, chain.problem, trajectory_vars(model), None)

    def data(self, chain) -> dict[str, float]:
        """The selection problem's own data (t_held, the targets) for a compiled-once model."""
        return selection_data(chain.problem, self.held(chain)["held"])

    def options(self, chain, compiled):
        prof = chain.profile
        eps_start = min(max(prof.selection.eps_start, prof.schedule.eps_end), prof.schedule.eps_start)
        return {"schedule": {"eps_start": eps_start, "polish": False}, "ipopt": {"tol": prof.selection.tol}}


#: the stages of a solve, in order
STAGES: tuple[type[Stage], ...] = (Benchmark, Bilevel, Lexicographic, Select)


def initial_start(prob: Problem, start: Start) -> dict[str, np.ndarray] | None:
    """The primary solve's start: the sweep of a sweep start, None for the benchmark start (13)."""
    return None if start.kind == "benchmark" else quasi_static_sweep(prob, start.p_y, start.schedule)


def solve_chain(prob: Problem, profile: SolverProfile, start: Start, deadline: float | None = None) -> Chain:
    """Every stage that applies, each compiled for `prob` and solved once (a fresh solve)."""
    chain = Chain(prob, profile, initial_start(prob, start), deadline)
    for stage in (cls() for cls in STAGES):
        if stage.applies(chain):
            compiled = stage.build(prob, chain)
            held = stage.held(chain)
            result = PreparedMPEC(
                compiled.model,
                profile,
                in_place=stage.in_place,
                **stage.options(chain, compiled),
                **chain.ipopt_limit(),
            ).solve()
            chain.results.append(StageResult(stage.name, compiled, result, held))
    return chain


def chain_plan(chain: Chain, spec: dict, problem: Problem | None = None) -> Plan:
    """The plan of a solved chain: mapped back from its last stage, or from the primary one when the
    selection failed (the plan then says it is no canonical plan). `spec` is plan.json's resolved
    spec, `problem` the data the plan's margins are computed with (default the chain's)."""
    results = chain.results
    selection = results[-1] if results[-1].name == "selection" else None
    final = results[-2] if selection is not None and not selection.result.ok else results[-1]
    solver = plan_solver_record([(r.name, r.result) for r in results], final.result)
    for r in results:
        if (
            "primary_hold" in r.held
        ):  # what the lexicographic stage held: t+ >= fraction x first_optimum (docs/beyond.md)
            solver["stages"][results.index(r)]["primary_hold"] = r.held["primary_hold"]
    compiled = final.compiled if problem is None else dataclasses.replace(final.compiled, problem=problem)
    plan = plan_from_model(
        compiled,
        status=final.result.status,
        message=final.result.message,
        spec=spec,
        solver=solver,
        versions=versions(),
    )
    if selection is None:
        return plan
    prob, held = compiled.problem, selection.held
    record = Selection(
        rule=prob.selection,
        slack=SLACK,
        primary=held["primary"],
        held=held["held"],
        status=selection.result.status,
        message=selection.result.message,
        value=selection.result.objective if selection.result.ok else None,
    )
    update: dict[str, Any] = {"selection": record}
    if selection.result.ok:
        update["mpec"] = {**plan.mpec, **selection_claims(prob, held["held"])}
    return plan.model_copy(update=update)
