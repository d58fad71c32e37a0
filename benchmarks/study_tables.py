"""The mass-mismatch study's record as the compact tables of docs/replay.md.

    .venv/bin/python benchmarks/study_tables.py runs/mass-mismatch.json [--write]

Prints (or writes between the `<!-- study-tables -->` markers of docs/replay.md) one table per part:
a row per planned mass and formulation, a column per (family, finger, profile), each cell
"pivoted/n (as planned)" at the mass rows' friction error; then the friction sweep at the true mass;
then the verdict lines that report a difference. The numbers are the record's, nothing recomputed.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
from doc_tables import write_between

DOC = ROOT / "docs" / "replay.md"


def _cell(c: dict) -> str:
    return f"{c['pivoted']}/{c['trials']} ({c['as_planned']})"


def mass_tables(record: dict) -> list[str]:
    cfg, plans = record["config"], record["plans"]
    columns = [(fam, f, p) for fam in ("paper", "exec") for f in cfg["fingers"] for p in cfg["profiles"]]
    rows: dict[str, dict[tuple, dict]] = defaultdict(lambda: defaultdict(dict))
    for c in record["cells"]:
        plan = plans[c["plan"]]
        if c["mu_noise"] == cfg["mu_noise"]:
            key = (round(1e3 * plan["planned_mass"]), plan["formulation"])
            rows[plan["object"]][key][(plan["family"], c["finger"], c["profile"])] = c
    lines = []
    for obj, by_row in rows.items():
        lines += [
            f"**{obj}**, friction error {cfg['mu_noise']:g}: pivoted/n (as planned)",
            "",
            "| planned g | formulation | " + " | ".join(f"{fam} {f} {p}" for fam, f, p in columns) + " |",
            "|---" * (len(columns) + 2) + "|",
        ]
        for (mass, form), cells in sorted(by_row.items()):
            lines.append(
                f"| {mass} | {form} | "
                + " | ".join(_cell(cells[col]) if col in cells else "-" for col in columns)
                + " |"
            )
        lines.append("")
    return lines


def friction_table(record: dict) -> list[str]:
    cfg, plans = record["config"], record["plans"]
    levels = sorted({c["mu_noise"] for c in record["cells"]})
    cols = [(f, p, m) for f in cfg["fingers"] for p in cfg["profiles"] for m in levels]
    by_row: dict[tuple, dict] = defaultdict(dict)
    for c in record["cells"]:
        plan = plans[c["plan"]]
        if plan["for_true_mass"]:
            by_row[(plan["object"], plan["family"], plan["formulation"])][
                (c["finger"], c["profile"], c["mu_noise"])
            ] = c
    lines = [
        "**Friction sweep** (plans for the true mass): pivoted/n (as planned) per finger, profile and friction error",
        "",
        "| part | family | formulation | " + " | ".join(f"{f} {p} {m:g}" for f, p, m in cols) + " |",
        "|---" * (len(cols) + 3) + "|",
    ]
    for (obj, fam, form), cells in sorted(by_row.items()):
        lines.append(
            f"| {obj} | {fam} | {form} | "
            + " | ".join(_cell(cells[col]) if col in cells else "-" for col in cols)
            + " |"
        )
    return lines + [""]


def drive_table(record: dict) -> list[str]:
    """The controller's drive per configuration: the median over its mass cells of the cells' median
    RMS drive [N] and of that over the plan's worst mass margin."""
    cfg, plans = record["config"], record["plans"]
    groups: dict[tuple, list[dict]] = defaultdict(list)
    for c in record["cells"]:
        plan = plans[c["plan"]]
        if c["mu_noise"] == cfg["mu_noise"]:
            groups[(plan["object"], plan["family"], c["finger"], c["profile"])].append(c)
    lines = [
        (
            "**The controller's drive** (mass cells; median over the cells of each cell's median RMS drive, and of "
            "drive / worst mass margin)"
        ),
        "",
        "| part | family | finger | profile | drive N | drive / margin | pivoted, not as planned |",
        "|---|---|---|---|---|---|---|",
    ]
    for (obj, fam, f, p), cells in sorted(groups.items()):
        ratios = [c["drive_per_margin"] for c in cells if c["drive_per_margin"] is not None]
        lines.append(
            f"| {obj} | {fam} | {f} | {p} | {statistics.median(c['drive_rms_median'] for c in cells):.3g} | "
            f"{statistics.median(ratios):.3g} | {sum(c['controller_successes'] for c in cells)} |"
            if ratios
            else f"| {obj} | {fam} | {f} | {p} | {statistics.median(c['drive_rms_median'] for c in cells):.3g} | - | "
            f"{sum(c['controller_successes'] for c in cells)} |"
        )
    return lines + [""]


def verdicts(record: dict) -> list[str]:
    shown = [v["line"] for v in record["verdicts"] if "bilevel > benchmark at" in v["line"]]
    return (
        [f"Verdict lines that show a difference ({len(shown)} of {len(record['verdicts'])} configurations):", ""]
        + [f"    {v}" for v in shown]
        + [""]
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("record", type=Path)
    ap.add_argument("--write", action="store_true", help=f"write the tables into {DOC.relative_to(ROOT)}")
    args = ap.parse_args()
    record = json.loads(args.record.read_text())
    lines = mass_tables(record) + friction_table(record) + drive_table(record) + verdicts(record)
    print("\n".join(lines))
    if args.write:
        write_between(DOC, "study-tables", lines)
        print(f"wrote {DOC}")


if __name__ == "__main__":
    main()
