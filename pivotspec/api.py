"""The public pipeline: spec -> compile -> solve -> Plan -> check -> run directory.

The bilevel problem is warm-started from the benchmark plan (model.md 2.5): the benchmark's
trajectory is feasible for the bilevel constraints, so the bilevel solve starts where the
benchmark ends and can only improve the worst-case margin from there.
"""

from __future__ import annotations

import dataclasses
import json
import time
from dataclasses import dataclass
from pathlib import Path

from pivotspec.compile import CompiledMPEC, compile_problem, plan_from_model
from pivotspec.compile.initial import quasi_static_sweep, trajectory_values, trajectory_vars
from pivotspec.compile.selection import SLACK, build_selection, held_margins, selection_claims
from pivotspec.model import CERTIFICATE_FILE, PLAN_FILE, Certificate, Plan, Problem, Selection, problem_from_spec
from pivotspec.rundir import RUN_FILE, run_path, run_status, spec_yaml, write_run
from pivotspec.solve import MPECResult, SolverProfile, load_profile, solve_mpec
from pivotspec.solve.profiles import Start
from pivotspec.spec import Spec, with_defaults
from pivotspec.pipeline.records import plan_solver_record, versions

@dataclass
class Solved:
    """A plan with the MPEC results behind it: `stages` is (name, problem, result) per solve (empty
    after a multi-start, whose starts may run in other processes: `plan.starts` records them)."""

    plan: Plan
    problem: Problem
    stages: list[tuple[str, Problem, MPECResult]]
    wall_time: float


def _ipopt_limit(profile: str, time_limit: float | None, start: float) -> dict:
    """IPOPT's wall-time limit for the next solve: what remains of `time_limit` s since `start`, at most the profile's own."""
    if time_limit is None:
        return {}
    return {"time_limit": max(min(load_profile(profile).time_limit, start + time_limit - time.perf_counter()), 1e-2)}


def solve_spec(spec: Spec, profile: "str | SolverProfile | None" = None, time_limit: float | None = None, start: Start | None = None) -> Solved:
    """Compile and solve a resolved spec into a Plan; a failed solve is a Plan with its status.

    `time_limit` (s) bounds the wall time of all solves together (batch timeouts): each IPOPT solve
    gets what remains of it, and a solve that runs out is a Plan with status `time_limit`.
    A profile with two or more `starts` solves from each (`pivotspec.solve.multistart`); `start`
    solves from that one start only (None: the profile's `start`).
    """
    begin = time.perf_counter()
    prob = problem_from_spec(spec)
    profile = profile or spec.solver
    if start is None and len(load_profile(profile).starts) > 1:
        from pivotspec.solve.multistart import solve_starts

        plan = solve_starts(spec, profile, load_profile(profile), time_limit, solve_start)
        return Solved(plan, prob, [], time.perf_counter() - begin)
    # a sweep start solves the problem itself from its sweep; the benchmark start goes through (13)
    start = start or load_profile(profile).start
    sweep = None if start.kind == "benchmark" else quasi_static_sweep(prob, start.p_y, start.schedule)
    warm, stages = sweep, []
    if prob.uncertainty == "none" or sweep is None:
        bench = dataclasses.replace(prob, uncertainty="none")
        compiled = compile_problem(bench, start=sweep)
        stages.append(("benchmark", bench, solve_mpec(compiled.model, profile, in_place=True, **_ipopt_limit(profile, time_limit, begin))))
        # warm start from the benchmark plan when it is certified, else from the quasi-static sweep
        warm = trajectory_values(compiled.trajectory) if stages[0][2].ok else None
    if prob.uncertainty != "none":
        compiled = compile_problem(prob, start=warm)
        # the lexicographic stage re-solves this model, so it must stay untransformed
        lexicographic = prob.objective == "lexicographic"
        stages.append(("bilevel", prob, solve_mpec(compiled.model, profile, in_place=not lexicographic, **compiled.solver_overrides, **_ipopt_limit(profile, time_limit, begin))))
    held = None
    if prob.objective == "lexicographic" and stages[-1][2].ok:  # docs/beyond.md: then the secondary margin
        from pivotspec.solve.lexicographic import solve_lexicographic

        result, held = solve_lexicographic(compiled.model, prob.primary_fraction, prob.alpha, profile, in_place=True, **compiled.solver_overrides, **_ipopt_limit(profile, time_limit, begin))
        stages.append(("lexicographic", prob, result))
    selection = None
    if prob.selection != "none" and prob.uncertainty != "none" and stages[-1][2].ok:
        compiled, selection = _select(compiled, warm, stages, profile, time_limit, begin)
    # a failed selection leaves the primary plan in place: its stage's status is the plan's
    final = stages[-2 if selection is not None and selection.status != "optimal" else -1][2]
    solver = plan_solver_record([(name, r) for name, _, r in stages], final)
    if held is not None:  # what the lexicographic stage held: t+ >= fraction x first_optimum (docs/beyond.md)
        solver["stages"][[name for name, _, _ in stages].index("lexicographic")]["primary_hold"] = held
    plan = plan_from_model(
        compiled, status=final.status, message=final.message, spec=with_defaults(spec).model_dump(mode="json"), solver=solver, versions=versions()
    )
    if selection is not None and selection.status == "optimal":
        plan = plan.model_copy(update={"mpec": {**plan.mpec, **selection_claims(prob, selection.held)}})
    return Solved(plan.model_copy(update={"selection": selection}), prob, stages, time.perf_counter() - begin)


def _select(compiled: CompiledMPEC, start: "dict | None", stages: list, profile: "str | SolverProfile", time_limit: float | None,
            begin: float) -> tuple[CompiledMPEC, Selection]:  # fmt: skip
    """The selection stage (docs/selection.md) after the primary solve of `compiled`: the plan the
    spec's `robustness.selection` criterion picks with the primary worst case held, solved from
    `start`, the primary solve's own start (the benchmark plan or a sweep: where the primary plan
    lands in its optimal set is an accident of rounding, its start is not), else from the primary
    plan. Appends its MPEC result to `stages`; returns the compiled selection problem (the primary
    one when the selection fails) and its record."""
    prob, t = compiled.problem, compiled.robust.t
    primary = {side: float(t[side].value) for side in ("plus", "minus")}
    held = held_margins(primary["plus"], primary["minus"])
    model = build_selection(prob, trajectory_values(compiled.trajectory) if start is None else start, held)
    prof = load_profile(profile)
    eps_start = min(max(prof.selection.eps_start, prof.schedule.eps_end), prof.schedule.eps_start)
    result = solve_mpec(model, prof, in_place=True, schedule={"eps_start": eps_start, "polish": False},
                        ipopt={"tol": prof.selection.tol}, **_ipopt_limit(profile, time_limit, begin))  # fmt: skip
    stages.append(("selection", prob, result))
    record = Selection(rule=prob.selection, slack=SLACK, primary=primary, held=held, status=result.status, message=result.message,
                       value=result.objective if result.ok else None)  # fmt: skip
    if not result.ok:
        return compiled, record
    return CompiledMPEC(model, prob, trajectory_vars(model), None), record


def solve_start(spec: Spec, profile: "str | SolverProfile", start: Start, time_limit: float | None) -> Plan:
    """The plan of one start (a multi-start's unit of work, run in its own process)."""
    return solve_spec(spec, profile, time_limit, start).plan


@dataclass
class Run:
    """A finished compile-solve(-check): where it was written and what it holds."""

    path: Path
    solved: Solved
    certificate: Certificate | None

    @property
    def status(self) -> str:
        """`optimal` (solved and, if checked, certified), `check_failed`, or the failed solve's status."""
        return run_status(self.solved.plan.status, None if self.certificate is None else self.certificate.verdict)


def run(spec: Spec, profile: str | None = None, out: Path | None = None, check: bool = True, time_limit: float | None = None) -> Run:
    """Compile, solve and (by default) check `spec`; write its run directory atomically (`time_limit`: see `solve_spec`)."""
    profile = profile or spec.solver
    solved = solve_spec(spec, profile, time_limit)
    certificate = None
    if check:  # CVXPY and the LP solvers load only when a plan is checked
        from pivotspec.check import certify_plan

        certificate = certify_plan(solved.plan, profile)  # the profile solved with: a user's file is not in solvers/
    result = Run(run_path(spec, profile, out), solved, certificate)
    record = {
        "complete": True,
        "status": result.status,
        "solve_status": solved.plan.status,
        "verdict": None if certificate is None else certificate.verdict,
        "profile": profile,
        "wall_time": solved.wall_time,
    }
    files = {"spec.yaml": spec_yaml(spec), PLAN_FILE: solved.plan.model_dump_json(indent=1)}
    if certificate is not None:
        files[CERTIFICATE_FILE] = certificate.model_dump_json(indent=1)
    files[RUN_FILE] = json.dumps(record, indent=1)
    result.path = write_run(result.path, files, certified=result.status == "optimal" and certificate is not None)
    return result
