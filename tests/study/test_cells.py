"""A study's cells, tests and verdicts from trial records of known outcome (contract of issue 26:
`pivoted`, `as_planned`, `misses`, `drive`)."""

from __future__ import annotations

import math

import pytest

from pivotspec.study.massmismatch import StudyConfig, Target, build_record, record_text, summarize_cell
from pivotspec.study.report import tables
from pivotspec.study.stats import fisher_greater, wilson


def trial(seed: int, pivoted: bool, as_planned: bool, drive: float, reason: str | None = None, misses=()) -> dict:
    return {
        "seed": seed,
        "pivoted": pivoted,
        "as_planned": as_planned,
        "misses": list(misses),
        "reason": None if pivoted else reason or "stalled",
        "drive": {"rms": drive, "peak": 2 * drive},
        "wall_time": 1.0,
    }


def cell_trials(pivoted: int, as_planned: int, n: int) -> list[dict]:
    """n trials: the first `as_planned` as planned, the next up to `pivoted` pivoted off the plan's forces."""
    return [
        trial(i, i < pivoted, i < as_planned, 0.1 * (i + 1), misses=() if i < as_planned else ("force_rms",))
        for i in range(n)
    ]


def plan(name: str, mass: float, uncertainty: str, margin: float | None, fam: str = "paper") -> dict:
    return {
        "plan": name,
        "run": f"{name}-0123456789",
        "object": "gear1",
        "family": fam,
        "pairing": "abc",
        "certificate": "certified",
        "planned_mass": mass,
        "uncertainty": uncertainty,
        "formulation": "benchmark" if uncertainty == "none" else "bilevel-mass",
        "cone_usage": 1.0,
        "eps_plus": margin,
        "eps_minus": 0.5,
        "mass_margin": margin,
        "eps_needed": 0.29,
        "for_true_mass": mass == 0.14,
    }


def test_a_cell_counts_its_verdicts_and_the_controller_s_successes():
    cell = summarize_cell(cell_trials(pivoted=6, as_planned=4, n=10), margin=0.25)
    assert (cell["trials"], cell["pivoted"], cell["as_planned"], cell["controller_successes"]) == (10, 6, 4, 2)
    assert cell["pivoted_ci"] == pytest.approx(list(wilson(6, 10)), rel=1e-5)
    assert cell["as_planned_ci"] == pytest.approx(list(wilson(4, 10)), rel=1e-5)
    assert cell["reasons"] == {"stalled": 4} and cell["misses"] == {"force_rms": 2}
    assert cell["drive_rms_median"] == pytest.approx(0.55) and cell["drive_per_margin"] == pytest.approx(0.55 / 0.25)
    assert "wall_time" not in cell["outcomes"][0]


def test_a_cell_without_a_margin_has_no_drive_ratio():
    cell = summarize_cell([trial(0, False, False, math.nan)], margin=None)
    assert cell["drive_rms_median"] is None and cell["drive_per_margin"] is None


def study_record() -> dict:
    plans = [
        plan("b140", 0.14, "none", 0.2),
        plan("m140", 0.14, "mass", 0.4),
        plan("b170", 0.17, "none", 0.3),
        plan("m170", 0.17, "mass", 0.5),
        plan("m110", 0.11, "mass", 0.3),
    ]
    counts = {0: (6, 10), 1: (8, 10), 2: (0, 20), 3: (20, 20), 4: (3, 10)}
    cells = [
        {"plan": i, "finger": "floating", "profile": "default", "mu_noise": 0.1}
        | summarize_cell(cell_trials(k, k, n), plans[i]["mass_margin"])
        for i, (k, n) in counts.items()
    ]
    cfg = StudyConfig(fingers=("floating",), profiles=("default",))
    return build_record(plans, cells, cfg, [Target("gear1", 0.14, (), 10)])


def test_bilevel_and_benchmark_are_tested_at_each_planned_mass():
    record = study_record()
    tests = {t["planned_mass"]: t for t in record["tests"]}
    assert tests[0.17]["p_value"] == pytest.approx(fisher_greater(20, 20, 0, 20)) and tests[0.17]["significant"]
    assert tests[0.14]["p_value"] == pytest.approx(fisher_greater(8, 10, 6, 10)) and not tests[0.14]["significant"]
    assert tests[0.11] == {
        "object": "gear1",
        "family": "paper",
        "finger": "floating",
        "profile": "default",
        "mu_noise": 0.1,
        "planned_mass": 0.11,
        "untested": "no replayed benchmark plan",
    }
    (line,) = [v["line"] for v in record["verdicts"]]
    assert line == (
        "gear1 paper floating default mu error 0.1: bilevel > benchmark at 170 g (p < 1e-4); not shown at "
        f"140 g (p = {fisher_greater(8, 10, 6, 10):.2g}); untested at 110 g (no replayed benchmark plan)"
    )


def test_the_record_text_is_sorted_and_the_tables_read_by_mass():
    record = study_record()
    text = record_text(record)
    assert text == record_text(study_record()) and text.endswith("}\n") and '"wall_time"' not in text
    (table,) = tables(record)
    assert [row[3:5] for row in table.rows] == [
        ("110", "bilevel-mass"),
        ("140", "benchmark"),
        ("140", "bilevel-mass"),
        ("170", "benchmark"),
        ("170", "bilevel-mass"),
    ]
    assert table.rows[1][9:12] == ("6/10 [0.31-0.83]", "6/10 [0.31-0.83]", "0")
