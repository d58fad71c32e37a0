"""The public Python API (`import pivotspec as ps`, docs/python-api.md) and the pipeline behind it:
spec -> compile -> solve -> Plan -> check -> run directory.

`solve` is `run` for a user: the same solve, check and run directory, with a failed solve raised as
`SolveFailed` instead of returned. `check`, `replay`, `batch` and `report` are the functions the
CLI's commands call, with Python values instead of option strings. `solve_spec` is the chain of
stages (pivotspec.pipeline); it and the solver stack load on first use, so importing this module
loads no Pyomo, CasADi, CVXPY, PyBullet or matplotlib.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pivotspec.model import Certificate, Plan
from pivotspec.planning import Run, run, write_solved
from pivotspec.spec import Spec, load_spec

if TYPE_CHECKING:  # types only: the modules load inside the functions that use them (the pipeline: Pyomo, CasADi)
    from rich.console import Console

    from pivotspec.batch import BatchResult
    from pivotspec.pipeline.solving import Solved, solve_spec
    from pivotspec.replay import MpcSettings, ReplayProfile, RunPlan
    from pivotspec.report import Report

__all__ = ["Replay", "Run", "SolveFailed", "Solved", "Trial", "batch", "check", "replay", "report", "run", "solve",
           "solve_spec", "write_solved"]  # fmt: skip

#: a file or folder argument: a string or a path
StrPath = str | Path


def __getattr__(name: str) -> Any:
    """`solve_spec` and `Solved` (pivotspec.pipeline.solving), imported when first used."""
    if name in ("solve_spec", "Solved"):
        from pivotspec.pipeline import solving

        return getattr(solving, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


class SolveFailed(RuntimeError):
    """`solve` found no plan. `status` is the solver's (`infeasible`, `failed`, `time_limit`), `message`
    its message, `run` the Run written for it (`run.path`; its `run.plan` is the last iterate, kept
    for diagnosis and never a plan to execute)."""

    def __init__(self, run: Run) -> None:
        self.run, self.status, self.message = run, run.solve_status, run.plan.message
        where = "" if run.path is None else f" (written to {run.path})"
        super().__init__(
            f"{run.plan.spec.get('name', 'spec')}: solve failed: status {self.status}: {self.message}{where}"
        )


def solve(spec: Spec | StrPath, profile: str | None = None, *, out: StrPath | None = None, write: bool = True,
          check: bool = True, time_limit: float | None = None) -> Run:  # fmt: skip
    """Plan `spec` (a Spec, or a spec file) as `pivotspec compile-solve` does: compile, solve, check
    (unless not `check`) and write the run directory under `out` (None: the spec's output.dir, e.g.
    runs/; nothing when not `write`). `profile`: a solver profile's name or YAML file (None: the
    spec's); `time_limit` [s] bounds all solves.

    Returns the Run (`.plan`, `.certificate`, `.certified`, `.margins`, `.path`); a plan whose check
    fails is returned, not certified. Raises `SolveFailed` when the solver found no plan, SpecError
    for a spec file with errors, ValueError for a sweep (solve its variants with `batch`) or a bad
    profile, FileNotFoundError for a profile that does not exist.
    """
    if not isinstance(spec, Spec):
        spec = load_spec(spec)
    if spec.sweep:
        raise ValueError(f"{spec.name}: has a sweep of several specs; run it with `batch`")
    result = run(spec, profile, None if out is None else Path(out), check, time_limit, write)
    if result.solve_status != "optimal":
        raise SolveFailed(result)
    return result


def check(target: Run | Plan | StrPath, profile: str | None = None) -> Certificate:
    """Certify a plan independently, as `pivotspec check` does (LP re-solves, residuals of eq. 13,
    the selection): `target` a Run, a Plan, a run directory or a plan JSON file; `profile` the solver
    profile whose tolerances apply (None: the plan's). Returns the Certificate (`verdict`,
    `checks`, `failures`); writes nothing. Raises PlanInputError for a plan that cannot be checked."""
    from pivotspec.check import certify_plan, load_plan

    plan = target.plan if isinstance(target, Run) else target if isinstance(target, Plan) else load_plan(target)[0]
    return certify_plan(plan, profile=profile)


@dataclass(frozen=True)
class Trial:
    """One seeded replay trial, judged (a record of trials.json, docs/replay.md)."""

    seed: int  # the trial's seed: rerun it alone with replay(..., seed=seed, trials=1)
    pivoted: bool  # the part reached the goal angle and settled there
    as_planned: bool  # pivoted, and within the plan's force and timeline tolerances
    reason: str | None  # why it did not pivot (finger_slipped, dropped, wall_lost, stalled, ...); None if it did
    misses: list[str]  # of a pivoted trial: the tolerances it missed (force_rms, force_peak, timeline)
    time_of_failure: float | None  # simulated time of the failure [s]; None if it pivoted
    record: dict  # the whole record: true parameters, finger-force tracking [N], contact forces, events, ...

    @classmethod
    def from_record(cls, record: dict) -> Trial:
        """The trial of one record of trials.json's `trials`."""
        return cls(record["seed"], record["pivoted"], record["as_planned"], record["reason"], list(record["misses"]),
                   record["time_of_failure"], record)  # fmt: skip


@dataclass(frozen=True)
class Replay:
    """The trials of a replay (seed order), their `summary` (counts, reasons, tracking, speed), the
    whole trials.json content `data`, and `path`, the trials.json written (None: not written)."""

    trials: list[Trial]
    summary: dict
    data: dict
    path: Path | None

    @property
    def pivoted(self) -> int:
        """How many trials pivoted."""
        return sum(t.pivoted for t in self.trials)

    @property
    def as_planned(self) -> int:
        """How many trials pivoted as planned."""
        return sum(t.as_planned for t in self.trials)


def _replayed_run(target: Run | Plan | StrPath) -> tuple[RunPlan, bool]:
    """The plan to replay (with the Problem it solves, read with the model's checks) and whether its trials
    are written into its run directory: a run directory (read with its certificate's verdict) or a
    written Run are; an unwritten Run (its certificate's verdict) or a bare Plan (no verdict) are
    replayed in memory. ReplayInputError for a plan that is no plan or has no solution."""
    from pivotspec.model import PlanInputError, plan_problem
    from pivotspec.replay import ReplayInputError, RunPlan, load_run

    if isinstance(target, Run) and target.path is not None:
        target = target.path
    if not isinstance(target, (Run, Plan)):
        run_plan = load_run(Path(target))  # the one reader, with its checks (model.plan_problem)
        return run_plan, True
    plan = target.plan if isinstance(target, Run) else target
    verdict = target.certificate.verdict if isinstance(target, Run) and target.certificate is not None else None
    where = f"plan {plan.spec.get('name')!r}"
    if plan.status != "optimal":  # a failed solve's last iterate: load_run refuses it the same way
        raise ReplayInputError(f"{where}: the solve did not succeed (status {plan.status!r}); nothing to replay")
    try:
        prob = plan_problem(plan, where)
    except PlanInputError as exc:
        raise ReplayInputError(f"{where}: not a pivotspec plan: {'; '.join(exc.problems)}") from None
    # no folder: replay_run(write=False) reads none
    return RunPlan(Path(), plan.model_dump_json(), plan, prob, verdict), False


def replay(target: Run | Plan | StrPath, trials: int = 1, *, seed: int = 0, finger: str = "floating",
           true_mass: float | None = None, true_com: tuple[float, float] = (0.0, 0.0),
           true_mu: Mapping[str, float] | None = None, mu_noise: float = 0.0, force_noise: float = 0.0,
           profile: str | Path | ReplayProfile = "default", mpc: MpcSettings | None = None, frames: int | None = None,
           workers: int = 1, record: StrPath | None = None, force: bool = False) -> Replay:  # fmt: skip
    """Replay a certified plan in PyBullet, as `pivotspec replay` does: `trials` seeded trials (seeds
    seed, seed + 1, ...) with the `finger` named (floating, iiwa, ...) on a part whose true mass [kg],
    CoM shift (dx, dy) in the body frame [m] and frictions (`true_mu`: wall, floor, finger) may differ
    from the plan's, with relative friction noise `mu_noise` and finger-force noise `force_noise` [N];
    `mpc` re-plans from the measured state (None: open loop); `profile` the replay profile; `frames`
    rendered frames per trial (None: 6); `record` an MCAP file; `workers` processes.

    `target`: a run directory or a written Run (trials.json and replay/ are written into it), or an
    unwritten Run or a Plan (replayed in memory). A plan that is not certified is refused unless
    `force` (a bare Plan has no certificate). Raises ReplayInputError or ValueError for bad input,
    SpecError for a replay profile with errors. Error messages name the CLI's options (--true-com).
    """
    from pivotspec.replay import (
        TRIALS_FILE,
        Perturbation,
        ReplayInputError,
        ReplayProfile,
        load_replay_profile,
        replay_run,
    )

    prof = profile if isinstance(profile, ReplayProfile) else load_replay_profile(profile)
    pert = Perturbation(
        mass=true_mass, com=true_com, mu=dict(true_mu or {}), mu_noise=mu_noise, force_noise=force_noise
    )
    run_plan, write = _replayed_run(target)
    prob = run_plan.problem
    if mpc is not None:
        mpc.check(prob)
    if why := pert.com_problem(prob.geom):
        raise ReplayInputError(f"--true-com: {why}")
    if run_plan.verdict != "certified" and not force:
        where = run_plan.path if write else f"plan {run_plan.plan.spec.get('name')!r}"
        raise ReplayInputError(
            f"{where}: the plan is not certified (certificate verdict: {run_plan.verdict or 'no certificate.json'}); "
            "run `pivotspec check` on it, or pass --force (force=True) to replay it anyway"
        )
    more = {} if frames is None else {"frames": frames}
    data = replay_run(run_plan, trials, seed, finger, prof, pert, None if record is None else Path(record), workers,
                      write=write, control=mpc, **more)  # fmt: skip
    return Replay([Trial.from_record(r) for r in data["trials"]], data["summary"], data,
                  run_plan.path / TRIALS_FILE if write else None)  # fmt: skip


def batch(
    specs: Sequence[StrPath],
    out: StrPath = "runs/batch",
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    timeout: float | None = None,
    force: bool = False,
    console: Console | None = None,
) -> BatchResult:
    """Run spec files and folders (every sweep variant) through compile-solve-check on Dask workers, as
    `pivotspec batch` does: `workers` local processes (None: one per core) or an existing cluster at
    `scheduler`; `timeout` [s] of solving per spec; reuses complete runs under `out` unless `force`;
    progress on `console` (None: stderr). Returns the BatchResult: `rows` (one dict per variant, the
    columns of summary.csv), `certified`, `ok`, `folder`. Raises BatchInputError (nothing run) for bad
    specs or an unusable `out`, BatchInterrupted on SIGINT/SIGTERM (its `result` holds the rows)."""
    from pivotspec.batch import run_batch

    return run_batch([Path(s) for s in specs], Path(out), workers, scheduler, timeout, force, console=console)


def report(folder: Run | StrPath, fmt: str = "png", trial: int | None = None) -> Report:
    """Draw a run directory (or a written Run) or a batch folder from its files, as `pivotspec report`
    does: figures in `fmt` (png, svg, pdf), report.md and report.html; `trial` the seed of the replay
    trial drawn. Returns the Report (`figures`, `markdown`, `html`: the files written; `notes`).
    Raises ReportInputError for a folder that cannot be drawn, ValueError for an unwritten Run."""
    from pivotspec.report import write_report

    if isinstance(folder, Run):
        if folder.path is None:
            raise ValueError("report: the run was not written (solve it with write=True)")
        folder = folder.path
    return write_report(Path(folder), fmt, trial)
