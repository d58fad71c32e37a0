"""Reading a run directory back: is it a complete, valid result, and what row does it give.

After a run, the solver process reads its row from the files just written; before a batch, the
driver re-reads every complete directory (plan and certificate parsed, compared with the spec and
with each other) and reuses it only if all of that holds. Only `pivotspec.model` is needed.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from pivotspec.inputfiles import InputFileError, read_json_bounded, read_text_bounded
from pivotspec.model import CERTIFICATE_FILE, PLAN_FILE, Certificate, Plan, PlanInputError, read_model
from pivotspec.rundir import RUN_FILE, SPEC_FILE, spec_yaml
from pivotspec.spec import Spec

from .summary import CAPPED, PLANNER, margin_columns

# a run stopped by a time limit is no answer of the spec itself: a rerun (maybe with more time) retries it
RETRIED = ("time_limit",)


class InvalidRun(Exception):
    """A run directory that is absent, incomplete or inconsistent (the message says which)."""


@dataclass
class RunFiles:
    """The parsed files of one run directory."""

    path: Path
    record: dict
    plan: Plan
    certificate: Certificate


def read_run(path: Path, spec: Spec) -> RunFiles:
    """Parse a run directory of `spec` and check that its files belong together; raise InvalidRun."""
    try:  # bounded reads: a FIFO or a device in the folder is an invalid run, not a hang
        record = read_json_bounded(path / RUN_FILE, 1 << 20, RUN_FILE)
        written = read_text_bounded(path / SPEC_FILE, 1 << 20, SPEC_FILE)
        plan = read_model(path / PLAN_FILE, Plan)
        certificate = read_model(path / CERTIFICATE_FILE, Certificate)
    except (InputFileError, PlanInputError) as exc:
        raise InvalidRun(f"{path.name}: {exc}") from None
    if not isinstance(record, dict) or record.get("complete") is not True:
        raise InvalidRun(f"{path.name}: {RUN_FILE} does not mark the run complete")
    if written != spec_yaml(spec):
        raise InvalidRun(f"{path.name}: spec.yaml is not this variant's resolved spec")
    agree = (
        certificate.plan == plan.spec.get("name") == spec.name,
        certificate.plan_status == plan.status == record.get("solve_status"),
        certificate.verdict == record.get("verdict"),
    )
    if not all(agree):
        raise InvalidRun(f"{path.name}: {RUN_FILE}, plan.json and certificate.json disagree")
    return RunFiles(path, record, plan, certificate)


def reusable(path: Path, spec: Spec) -> RunFiles | None:
    """The run of `spec` at `path` if it is complete, valid and not one to retry; else None."""
    try:
        run = read_run(path, spec)
    except InvalidRun:
        return None
    return None if run.record.get("status") in RETRIED else run


def _reason(run: RunFiles) -> str:
    """Why a run is not a certified plan: the solver's message, or the failed checks."""
    if run.record["status"] == "optimal" and run.certificate.verdict == "certified":
        return ""
    if run.plan.status != "optimal":
        return run.plan.message
    return "; ".join(run.certificate.failures)


def run_result(run: RunFiles) -> dict:
    """A run's part of its summary row; margins only for a solved plan (a failed solve's last iterate is no plan)."""
    solved = run.plan.status == "optimal"
    worst = run.plan.margins.worst
    margins = {
        c.name: (value * c.factor if solved and (value := worst[c.field].value) is not None else None)
        for c in margin_columns()
    }
    # a margin the LP's cap sets is a bound, not a measurement: name those (issue 9)
    capped = [c.label for c in margin_columns() if solved and worst[c.field].capped]
    return {
        "status": run.record["status"],
        "verdict": run.certificate.verdict,
        "reason": _reason(run),
        **margins,
        CAPPED: ", ".join(capped),
        "solve_time [s]": run.plan.solver.get("solve_time"),
        "iterations": run.plan.solver.get("iterations"),
        "backend": run.plan.solver.get("backend"),
        # how the plan was solved (pivotspec.batch.resolve); None for a run written by `compile-solve`
        PLANNER: run.record.get("planner"),
    }
