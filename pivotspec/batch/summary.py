"""The batch summary: one row per variant, as `summary.csv` and `summary.json` in the batch folder.

A row holds the variant's name, source file and swept values, its status and certificate verdict,
every worst-case margin in display units, and the solver's effort. Rows of runs are built from the
run directory's own files (`pivotspec.batch.runs`), so the summary says what the files say.
"""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass
from pathlib import Path

from rich.markup import escape
from rich.table import Table

from pivotspec.model import uncertainty_sets
from pivotspec.outputfiles import write_text_atomic

from .variants import Variant

SUMMARY_FORMAT = "pivotspec-batch-summary/1"
CSV_FILE, JSON_FILE = "summary.csv", "summary.json"

# statuses of a row beyond a run's own (optimal, check_failed, infeasible, failed, time_limit)
ERROR, TIMEOUT, KILLED, NOT_RUN = "error", "timeout", "killed", "not_run"


@dataclass(frozen=True)
class MarginColumn:
    """A worst-case margin column: its plan.margins field, display unit and factor from SI, header label."""

    field: str
    unit: str
    factor: float
    label: str

    @property
    def name(self) -> str:
        """The summary column: `eps_plus [N]`."""
        return f"{self.field} [{self.unit}]"

    @property
    def header(self) -> str:
        """The terminal table's header: `eps+* [N]`."""
        return f"{self.label} [{self.unit}]"


def margin_columns() -> list[MarginColumn]:
    """Every worst-case margin of a plan, kind by kind, as `pivotspec.model.uncertainty_sets()` lists them."""
    return [MarginColumn(m.field, m.unit, m.factor, m.label) for kind in uncertainty_sets() for m in kind.margins]


RUN_COLUMNS = ("status", "verdict", "reason")
PAIRING = "finger_pairing"  # task.finger_pairing: the margins depend on it at coarse dt (docs/pairing-convergence.md)
CAPPED = "capped"  # the worst-case margins that their LP's cap sets, by label
PLANNER = "planner"  # compiled | reused | fallback: how the variant's plan was solved (pivotspec.batch.resolve)
EFFORT_COLUMNS = ("solve_time [s]", "iterations", "backend", PLANNER, "worker_time [s]", "reused", "run")


def columns(variants: list[Variant]) -> list[str]:
    """The summary's columns: name, source, every swept field of the batch, status, margins, effort."""
    swept = list(dict.fromkeys(k for v in variants for k in v.swept))
    return [
        "name",
        "source",
        *swept,
        PAIRING,
        *RUN_COLUMNS,
        *(c.name for c in margin_columns()),
        CAPPED,
        *EFFORT_COLUMNS,
    ]


def variant_row(variant: Variant, result: dict, root: Path) -> dict:
    """The full row of a variant: its identity and swept values, then what its run (or failure) gave."""
    try:
        source = str(variant.source.relative_to(root))
    except ValueError:
        source = str(variant.source)
    return {
        "name": variant.name,
        "source": source,
        **variant.swept,
        PAIRING: variant.spec.task.finger_pairing,
        "run": variant.key,
        **result,
    }


def failure(status: str, reason: str) -> dict:
    """The result of a variant that left no run directory: raised, timed out, killed, not run."""
    return {"status": status, "verdict": None, "reason": reason}


def table_rows(rows: list[dict], cols: list[str]) -> list[dict]:
    """Rows with every column present (absent values None), in column order."""
    return [{c: row.get(c) for c in cols} for row in rows]


def write_summary(folder: Path, rows: list[dict], cols: list[str]) -> tuple[Path, Path]:
    """Write summary.csv and summary.json (the same table) atomically into the batch folder."""
    full = table_rows(rows, cols)
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=cols, lineterminator="\n")
    writer.writeheader()
    writer.writerows({c: "" if v is None else v for c, v in row.items()} for row in full)
    write_text_atomic(folder / CSV_FILE, buf.getvalue())
    write_text_atomic(
        folder / JSON_FILE, json.dumps({"format": SUMMARY_FORMAT, "columns": cols, "rows": full}, indent=1)
    )
    return folder / CSV_FILE, folder / JSON_FILE


def _cell(value) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def summary_table(rows: list[dict], title: str) -> Table:
    """The summary for a terminal: name, status, verdict, the worst-case margins, solve time, iterations, planner,
    reused."""
    margins = margin_columns()
    shown = [
        "name",
        PAIRING,
        "status",
        "verdict",
        *(c.name for c in margins),
        CAPPED,
        "solve_time [s]",
        "iterations",
        PLANNER,
        "reused",
    ]
    headers = [
        "name",
        "pairing",
        "status",
        "verdict",
        *(c.header for c in margins),
        CAPPED,
        "solve [s]",
        "it",
        "planner",
        "reused",
    ]
    table = Table(title=title, title_justify="left")
    for col in headers:
        # a row is looked up by its name: never wrapped or folded, at any width (the others give way)
        name = col == "name"
        table.add_column(
            escape(col),  # "[mm]" is no markup
            no_wrap=name,
            overflow="ignore" if name else "fold",
            justify="left" if col in ("name", "pairing", "status", "verdict") else "right",
        )
    for row in rows:
        style = None if row.get("verdict") == "certified" else "red"
        table.add_row(*(escape(_cell(row.get(c))) for c in shown), style=style)
    return table
