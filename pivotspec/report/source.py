"""What a report reads: a run directory (plan, certificate, replay trials) or a batch folder.

Everything is read through `pivotspec.model`; nothing is re-solved. A missing or unreadable piece
that the report needs is a `ReportInputError` naming the file and what is wrong (the CLI prints it
and exits 2); an optional piece that is absent (no certificate, no replay) is a note in the report.
"""

from __future__ import annotations

import copy
import json
import os
from dataclasses import dataclass, field
from pathlib import Path

from pydantic import ValidationError

from pivotspec.inputfiles import InputFileError, InputProblems, read_json_bounded
from pivotspec.model import (
    CERTIFICATE_FILE,
    MAX_PLAN_BYTES,
    PLAN_FILE,
    Certificate,
    Plan,
    PlanInputError,
    Problem,
    load_plan,
    plan_problem,
    read_model,
    uncertainty_sets,
)
from pivotspec.spec import Spec, with_defaults

TRIALS_FILE = "trials.json"  # written by `pivotspec replay` into the run directory
TRIALS_FORMAT = (
    "pivotspec-trials/2"  # what the report reads (= pivotspec.replay.trials.TRIALS_FORMAT, not imported: no PyBullet)
)
SUMMARY_FILE = "summary.json"  # written by `pivotspec batch` into the batch folder
FORMULATION_FIELDS = ("robustness.uncertainty", "robustness.reformulation")  # what tells formulations apart


class ReportInputError(InputProblems):
    """A folder the report cannot draw: `where` (a path) and one line per problem."""


@dataclass(frozen=True)
class RunData:
    """One run directory as the report sees it; `certificate` and `trials` may be absent (None)."""

    path: Path
    plan: Plan
    prob: Problem
    certificate: Certificate | None
    trials: dict | None

    @property
    def name(self) -> str:
        return self.plan.spec["name"]

    @property
    def solved(self) -> bool:
        """Whether the solver produced a plan (a failed solve's last iterate is drawn, marked as failed)."""
        return self.plan.status == "optimal"

    @property
    def formulation(self) -> str:
        """`benchmark` (eq. 13) or `<kind>/<reformulation>` (eq. 17), e.g. `mass/kkt`."""
        rob = self.plan.spec["robustness"]
        return "benchmark" if rob["uncertainty"] == "none" else f"{rob['uncertainty']}/{rob['reformulation']}"


def is_run_dir(path: Path) -> bool:
    """A folder with a plan.json; one that is not a regular file (a FIFO, a device, a dangling
    link) is for `load_run` to refuse by name."""
    return os.path.lexists(path / PLAN_FILE)


def load_run(path: Path) -> RunData:
    """Read a run directory: plan.json (required, checked against its spec), certificate.json and
    trials.json (optional)."""
    if not path.is_dir():
        raise ReportInputError(str(path), ["not a directory (expected a run directory or a batch folder)"])
    if not is_run_dir(path):
        raise ReportInputError(
            str(path), [f"no {PLAN_FILE}: not a run directory (a batch folder holds run directories or {SUMMARY_FILE})"]
        )
    try:
        plan, plan_file = load_plan(path)
        prob = plan_problem(plan, str(plan_file))
        cert_file = path / CERTIFICATE_FILE
        certificate = read_model(cert_file, Certificate) if cert_file.exists() else None
    except PlanInputError as exc:
        raise ReportInputError(exc.where, exc.problems) from None
    return RunData(path, plan, prob, certificate, _read_trials(path / TRIALS_FILE))


def _read_json(path: Path):
    try:
        return read_json_bounded(path, MAX_PLAN_BYTES, path.name)
    except InputFileError as exc:
        raise ReportInputError(str(path), [str(exc)]) from None


def _read_trials(path: Path) -> dict | None:
    """trials.json of `pivotspec replay` (`{"format": TRIALS_FORMAT, "trials": [{"seed", "pivoted",
    "as_planned", "misses", "reason", ...}], "summary"}`), or None."""
    if not path.exists():
        return None
    data = _read_json(path)
    form = data.get("format") if isinstance(data, dict) else None
    if isinstance(data, dict) and form != TRIALS_FORMAT:
        raise ReportInputError(
            str(path),
            [
                (
                    f"format {form!r}: expected {TRIALS_FORMAT!r} (verdicts pivoted and as_planned; "
                    "`pivotspec replay` of this version writes it, run it again)"
                )
            ],
        )
    trials = data.get("trials") if isinstance(data, dict) else None
    if not isinstance(trials, list) or not all(
        isinstance(t, dict) and isinstance(t.get("pivoted"), bool) and isinstance(t.get("as_planned"), bool)
        for t in trials
    ):
        raise ReportInputError(
            str(path),
            [
                (
                    f'expected {{"format": "{TRIALS_FORMAT}", "trials": [{{"seed": ..., "pivoted": true|false, '
                    '"as_planned": true|false, "misses": [...], "reason": ...}, ...]}'
                )
            ],
        )
    return data


@dataclass
class BatchRow:
    """One variant of a batch: its name, swept values, status, verdict and worst-case margins in
    display units (plan.margins field -> value, None when not solved or infeasible)."""

    name: str
    swept: dict
    formulation: str
    status: str
    verdict: str | None
    margins: dict[str, float | None]
    run: Path | None = None
    reason: str = ""


@dataclass
class BatchData:
    path: Path
    rows: list[BatchRow]
    parameters: list[str]  # the swept fields that are not formulations, in sweep order
    notes: list[str] = field(default_factory=list)


def is_batch_dir(path: Path) -> bool:
    return path.is_dir() and (
        (path / SUMMARY_FILE).is_file() or any(is_run_dir(p) for p in path.iterdir() if p.is_dir())
    )


def _run_dirs(path: Path) -> list[Path]:
    return sorted(p for p in path.iterdir() if p.is_dir() and not p.name.startswith(".") and is_run_dir(p))


def _worst_display(run: RunData) -> dict[str, float | None]:
    """Worst case of every registered margin in display units; None unless the run solved."""
    worst = run.plan.margins.worst
    return {
        m.field: value * m.factor if run.solved and (value := worst[m.field].value) is not None else None
        for u in uncertainty_sets()
        for m in u.margins
    }


def _row_of_run(run: RunData, swept: dict) -> BatchRow:
    status = run.plan.status
    if status == "optimal" and run.certificate is not None and run.certificate.verdict != "certified":
        status = "check_failed"
    verdict = None if run.certificate is None else run.certificate.verdict
    reason = run.plan.message if not run.solved else "; ".join(run.certificate.failures) if run.certificate else ""
    return BatchRow(run.name, swept, run.formulation, status, verdict, _worst_display(run), run.path, reason)


def _flatten(tree, prefix: str = "") -> dict:
    if not isinstance(tree, dict):
        return {prefix: json.dumps(tree) if isinstance(tree, list) else tree}
    out: dict = {}
    for key, value in tree.items():
        out |= _flatten(value, f"{prefix}.{key}" if prefix else key)
    return out


def _differing(specs: list[dict]) -> list[str]:
    """The spec fields (dotted paths) whose values differ between runs and were set, not filled by
    `with_defaults` from other fields (f_u follows the mass): what the batch swept."""
    flat = [
        _flatten({k: v for k, v in s.items() if k not in ("name", "description", "output", "sweep")}) for s in specs
    ]
    paths = list(dict.fromkeys(p for f in flat for p in f))
    differ = [p for p in paths if len({json.dumps(f.get(p), sort_keys=True) for f in flat}) > 1]
    return [p for p in differ if not all(_is_default(s, p) for s in specs)]


def _is_default(spec: dict, path: str) -> bool:
    """Whether `with_defaults` gives field `path` of the resolved `spec` its value when it is left out."""
    tree = copy.deepcopy(spec)
    *parents, leaf = path.split(".")
    node = tree
    for part in parents:
        node = node[part]
    value, node[leaf] = node[leaf], None
    try:
        filled = _flatten(with_defaults(Spec.model_validate(tree)).model_dump(mode="json"))
    except (ValidationError, ValueError):  # the field has no default: the user set it
        return False
    return filled.get(path) == value


def _summary_rows(path: Path, runs: dict[str, RunData]) -> tuple[list[BatchRow], list[str]]:
    """Rows of `pivotspec batch`'s summary.json (format pivotspec-batch-summary/1): the swept
    columns stand between `source` and `status`; a row's run directory is `<batch>/<run>`."""
    data = _read_json(path)
    cols, rows = (data.get("columns"), data.get("rows")) if isinstance(data, dict) else (None, None)
    # a hand-edited file may hold anything: check every type the rows are read with
    if not (
        isinstance(cols, list)
        and all(isinstance(c, str) for c in cols)
        and {"source", "status"} <= set(cols)
        and isinstance(rows, list)
        and all(isinstance(r, dict) for r in rows)
    ):
        raise ReportInputError(
            str(path), ['expected {"columns": ["name", "source", <swept fields>, "status", ...], "rows": [{...}, ...]}']
        )
    swept_cols = cols[cols.index("source") + 1 : cols.index("status")]
    out = []
    for row in rows:
        swept = {c: row.get(c) for c in swept_cols}
        run = runs.get(str(row.get("run")))
        if run is not None:
            out.append(_row_of_run(run, swept))
            continue
        kind = swept.get("robustness.uncertainty")
        formulation = "benchmark" if kind == "none" else (kind or "?")
        out.append(
            BatchRow(
                str(row.get("name")),
                swept,
                formulation,
                str(row.get("status")),
                row.get("verdict"),
                {},
                None,
                str(row.get("reason") or ""),
            )
        )
    return out, swept_cols


def load_batch(path: Path) -> BatchData:
    """A batch folder: `summary.json` rows when present (with each run's plan), else every run
    directory inside it, its swept fields found as the spec fields that differ between runs."""
    runs = {p.name: load_run(p) for p in _run_dirs(path)}
    notes = []
    if (path / SUMMARY_FILE).is_file():
        rows, swept = _summary_rows(path / SUMMARY_FILE, runs)
    else:
        notes.append(
            f"no {SUMMARY_FILE} (not written by `pivotspec batch`): the swept fields are the spec fields that differ "
            "between the run directories"
        )
        swept = _differing([r.plan.spec for r in runs.values()])
        rows = [_row_of_run(r, {p: _flatten(r.plan.spec).get(p) for p in swept}) for r in runs.values()]
    if not rows:  # only a summary without rows: a folder without one is a batch only if it holds runs
        raise ReportInputError(
            str(path),
            [
                (
                    f"{SUMMARY_FILE} has no rows: nothing to draw (its rows, not the run directories beside it, are "
                    "the batch)"
                )
            ],
        )
    parameters = [p for p in swept if p not in FORMULATION_FIELDS]
    return BatchData(path, rows, parameters, notes)
