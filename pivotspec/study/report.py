"""The mass-mismatch study's printed tables, as text cells (the CLI draws them with rich).

One table per (object, family); a row per cell: the plan (planned mass, formulation, cone use,
worst mass margins, the eps the true part needs) and its trials (pivoted k/n with its Wilson
interval, as planned k/n, the controller's successes, the drive). Rows are ordered as the
verdicts read: finger, profile, friction error, then planned mass and formulation. A study of
several controllers (open loop, MPC) puts their trial columns side by side in one row, one group
per controller, MPC's with its failed re-plans.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .massmismatch import BENCHMARK

PLAN_HEADER = (
    "finger",
    "profile",
    "mu err",
    "planned g",
    "formulation",
    "cone use",
    "eps+* N",
    "eps-* N",
    "needs eps N",
)
TRIAL_HEADER = ("pivoted [95% CI]", "as planned [95% CI]", "controller", "drive N", "drive/margin", "not pivoted")
HEADER = PLAN_HEADER + TRIAL_HEADER  # the header of an open-loop study
#: the columns that hold names: never wrapped
NAME_COLUMNS = ("finger", "profile", "formulation")


@dataclass(frozen=True)
class TextTable:
    """A table as text: its title, rows and their header (`header(controls)`)."""

    title: str
    rows: list[tuple[str, ...]]
    header: tuple[str, ...] = HEADER


def header(controls: list[str]) -> tuple[str, ...]:
    """The columns of a study of `controls`: HEADER for open loop alone, else the trial columns
    once per controller (named by it), MPC's with its failed re-plans."""
    if controls == ["open"]:
        return HEADER
    per = [
        tuple(f"{c}: {col}" for col in TRIAL_HEADER) + ((f"{c}: re-plans failed",) if c == "mpc" else ())
        for c in controls
    ]
    return PLAN_HEADER + tuple(col for group in per for col in group)


def fmt(value: float | None, digits: int = 3) -> str:
    """A number to `digits` significant digits; `null` for None or NaN."""
    return "null" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.{digits}g}"


def count(k: int, n: int, ci: list[float] | None = None) -> str:
    """`k/n`, with the interval as `[lo-hi]` (rates to two decimals) when given."""
    return f"{k}/{n}" if ci is None else f"{k}/{n} [{ci[0]:.2f}-{ci[1]:.2f}]"


def reasons(cell: dict) -> str:
    """Why trials did not pivot, most frequent first (ties by name)."""
    return ", ".join(f"{k} {v}" for k, v in sorted(cell["reasons"].items(), key=lambda kv: (-kv[1], kv[0])))


def _plan_cells(plan: dict) -> tuple[str, ...]:
    return (
        f"{1e3 * plan['planned_mass']:g}",
        plan["formulation"],
        fmt(plan["cone_usage"]),
        fmt(plan["eps_plus"]),
        fmt(plan["eps_minus"]),
        fmt(plan["eps_needed"]),
    )


def _trial_cells(cell: dict) -> tuple[str, ...]:
    """The trial columns of one controller's cell (MPC's with its failed re-plans k/n)."""
    cells = (
        count(cell["pivoted"], cell["trials"], cell["pivoted_ci"]),
        count(cell["as_planned"], cell["trials"], cell["as_planned_ci"]),
        str(cell["controller_successes"]),
        fmt(cell["drive_rms_median"]),
        fmt(cell["drive_per_margin"]),
        reasons(cell),
    )
    return cells + ((count(cell["replans_failed"], cell["replans"]),) if "replans" in cell else ())


def cell_row(cell: dict, plan: dict, others: tuple[dict, ...] = ()) -> tuple[str, ...]:
    """One table row of a replayed cell, with the trial columns of the same cell under the other
    controllers (`others`, in the study's order) beside its own."""
    return (
        cell["finger"],
        cell["profile"],
        f"{cell['mu_noise']:g}",
        *_plan_cells(plan),
        *(c for one in (cell, *others) for c in _trial_cells(one)),
    )


def unreplayed_row(plan: dict, columns: int = len(HEADER)) -> tuple[str, ...]:
    """The row of a plan that was not replayed (not certified), `columns` wide."""
    return (
        "-",
        "-",
        "-",
        *_plan_cells(plan),
        *("-",) * (columns - len(PLAN_HEADER) - 1),
        f"not replayed: certificate {plan['certificate']}",
    )


def tables(record: dict) -> list[TextTable]:
    """The study's tables, one per (object, family) in the order of the plans."""
    cfg = record["config"]
    plans = record["plans"]
    controls = list(cfg.get("controls", ["open"]))
    columns = header(controls)
    groups: dict[tuple[str, str], list[tuple[tuple, tuple[str, ...]]]] = {}
    for plan in plans:
        groups.setdefault((plan["object"], plan["family"]), [])
        if plan["certificate"] != "certified":
            groups[(plan["object"], plan["family"])].append(
                ((-1, plan["planned_mass"]), unreplayed_row(plan, len(columns)))
            )
    # one row per (plan, finger, profile, friction error): its cells of every controller, in the study's order
    same: dict[tuple, dict[str, dict]] = {}
    for cell in record["cells"]:
        same.setdefault((cell["plan"], cell["finger"], cell["profile"], cell["mu_noise"]), {})[
            cell.get("control", "open")
        ] = cell
    for by_control in same.values():
        first, *others = (by_control[c] for c in controls)
        plan = plans[first["plan"]]
        order = (
            cfg["fingers"].index(first["finger"]),
            cfg["profiles"].index(first["profile"]),
            first["mu_noise"],
            plan["planned_mass"],
            plan["uncertainty"] != BENCHMARK,
        )
        groups[(plan["object"], plan["family"])].append((order, cell_row(first, plan, tuple(others))))
    true_mass = {t["name"]: t["true_mass"] for t in cfg["targets"]}
    return [
        TextTable(
            f"{obj} {fam}: plans replayed on the {1e3 * true_mass[obj]:g} g part, force noise {cfg['force_noise']:g} N",
            [row for _, row in sorted(rows, key=lambda r: r[0])],
            columns,
        )
        for (obj, fam), rows in groups.items()
    ]


def tests_line(record: dict) -> str:
    """What the verdicts rest on: the test, its level, and how many were run."""
    n = sum("p_value" in t for t in record["tests"])
    return (
        "verdicts: one-sided Fisher exact tests of bilevel > benchmark (pivoted), alpha = "
        f"{record['config']['alpha']:g} "
        f"each, {n} tests, uncorrected (if no plan pivots more often, at most about "
        f"{n * record['config']['alpha']:.1f} "
        "would pass by chance)"
    )


def speed_line(speed: dict | None) -> str | None:
    """The replay speed and, under MPC, the re-solve times (not part of the record: they depend on the machine)."""
    if not speed:
        return None
    mpc = speed.get("mpc")
    resolves = (
        ""
        if not mpc or not mpc["count"]
        else (
            f"; MPC re-solves: {mpc['count']}, {mpc['failed']} failed, {mpc['overrun']} overrun, median "
            f"{mpc['solve_time_median']:.3f} s, "
            f"p95 {mpc['solve_time_p95']:.3f} s, max {mpc['solve_time_max']:.3f} s"
        )
    )
    return (
        f"replay speed: {speed['sim_seconds_per_wall_second_per_core']:.2f} simulated s per wall s per core "
        f"({speed['trials']} trials, {speed['wall_time']:.0f} s wall on {speed['workers']} processes){resolves}"
    )


__all__ = [
    "HEADER",
    "NAME_COLUMNS",
    "PLAN_HEADER",
    "TRIAL_HEADER",
    "TextTable",
    "cell_row",
    "count",
    "fmt",
    "header",
    "reasons",
    "speed_line",
    "tables",
    "tests_line",
    "unreplayed_row",
]
