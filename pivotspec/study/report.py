"""The mass-mismatch study's printed tables, as text cells (the CLI draws them with rich).

One table per (object, family); a row per cell: the plan (planned mass, formulation, cone use,
worst mass margins, the eps the true part needs) and its trials (pivoted k/n with its Wilson
interval, as planned k/n, the controller's successes, the drive). Rows are ordered as the
verdicts read: finger, profile, friction error, then planned mass and formulation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .massmismatch import BENCHMARK

HEADER = ("finger", "profile", "mu err", "planned g", "formulation", "cone use", "eps+* N", "eps-* N", "needs eps N",
          "pivoted [95% CI]", "as planned [95% CI]", "controller", "drive N", "drive/margin", "not pivoted")
#: the columns that hold names: never wrapped
NAME_COLUMNS = ("finger", "profile", "formulation")


@dataclass(frozen=True)
class TextTable:
    """A table as text: its title and rows of HEADER's cells."""

    title: str
    rows: list[tuple[str, ...]]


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
    return (f"{1e3 * plan['planned_mass']:g}", plan["formulation"], fmt(plan["cone_usage"]), fmt(plan["eps_plus"]),
            fmt(plan["eps_minus"]), fmt(plan["eps_needed"]))


def cell_row(cell: dict, plan: dict) -> tuple[str, ...]:
    """One table row of a replayed cell."""
    return (cell["finger"], cell["profile"], f"{cell['mu_noise']:g}", *_plan_cells(plan),
            count(cell["pivoted"], cell["trials"], cell["pivoted_ci"]),
            count(cell["as_planned"], cell["trials"], cell["as_planned_ci"]), str(cell["controller_successes"]),
            fmt(cell["drive_rms_median"]), fmt(cell["drive_per_margin"]), reasons(cell))


def unreplayed_row(plan: dict) -> tuple[str, ...]:
    """The row of a plan that was not replayed (not certified)."""
    return ("-", "-", "-", *_plan_cells(plan), "-", "-", "-", "-", "-", f"not replayed: certificate {plan['certificate']}")


def tables(record: dict) -> list[TextTable]:
    """The study's tables, one per (object, family) in the order of the plans."""
    cfg = record["config"]
    plans = record["plans"]
    groups: dict[tuple[str, str], list[tuple[tuple, tuple[str, ...]]]] = {}
    for plan in plans:
        groups.setdefault((plan["object"], plan["family"]), [])
        if plan["certificate"] != "certified":
            groups[(plan["object"], plan["family"])].append(((-1, plan["planned_mass"]), unreplayed_row(plan)))
    for cell in record["cells"]:
        plan = plans[cell["plan"]]
        order = (cfg["fingers"].index(cell["finger"]), cfg["profiles"].index(cell["profile"]), cell["mu_noise"],
                 plan["planned_mass"], plan["uncertainty"] != BENCHMARK)
        groups[(plan["object"], plan["family"])].append((order, cell_row(cell, plan)))
    true_mass = {t["name"]: t["true_mass"] for t in cfg["targets"]}
    return [TextTable(f"{obj} {fam}: plans replayed on the {1e3 * true_mass[obj]:g} g part, "
                      f"force noise {cfg['force_noise']:g} N", [row for _, row in sorted(rows, key=lambda r: r[0])])
            for (obj, fam), rows in groups.items()]


def tests_line(record: dict) -> str:
    """What the verdicts rest on: the test, its level, and how many were run."""
    n = sum("p_value" in t for t in record["tests"])
    return (f"verdicts: one-sided Fisher exact tests of bilevel > benchmark (pivoted), alpha = {record['config']['alpha']:g} "
            f"each, {n} tests, uncorrected (if no plan pivots more often, at most about {n * record['config']['alpha']:.1f} "
            "would pass by chance)")


def speed_line(speed: dict | None) -> str | None:
    """The replay speed (not part of the record: it depends on the machine)."""
    if not speed:
        return None
    return (f"replay speed: {speed['sim_seconds_per_wall_second_per_core']:.2f} simulated s per wall s per core "
            f"({speed['trials']} trials, {speed['wall_time']:.0f} s wall on {speed['workers']} processes)")


__all__ = ["HEADER", "NAME_COLUMNS", "TextTable", "cell_row", "count", "fmt", "reasons", "speed_line", "tables", "tests_line",
           "unreplayed_row"]
