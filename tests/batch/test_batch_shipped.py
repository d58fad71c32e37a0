"""The 12 shipped specs and the gear-1 mass sweep (20 variants) as one batch on 2 local workers.

One solved batch is shared by the tests of this file: every row certified, the summary equal to
the per-run plans and certificates (and to plans solved in the test's own process),
stable run directories, and a rerun that reuses every run without recomputing any.
"""

from __future__ import annotations

import json

import pytest
from batch_support import ROOT, SPECS, batch, complete_runs, leftovers, summary

from pivotspec.api import solve_spec
from pivotspec.batch import margin_columns
from pivotspec.rundir import run_key
from pivotspec.spec import load_specs

SWEEP = SPECS / "sweeps" / "gear1-mass-mismatch.yaml"
MARGINS = [(c.name, c.field, c.factor) for c in margin_columns()]


@pytest.fixture(scope="module")
def shipped(tmp_path_factory):
    out = tmp_path_factory.mktemp("shipped") / "batch"
    result = batch(SPECS, SWEEP, "--workers", 2, "--out", out, timeout=1200)
    return out, result


def test_every_variant_certified(shipped):
    out, result = shipped
    assert result.returncode == 0, result.stdout + result.stderr
    rows, _ = summary(out)
    expected = [v for path in sorted(SPECS.glob("*.yaml")) for v in load_specs(path)] + load_specs(SWEEP)
    assert [r["name"] for r in rows] == [v.name for v in expected]  # input order, 12 + 8
    assert len(rows) == 20
    for row, variant in zip(rows, expected):
        assert (row["status"], row["verdict"], row["reused"]) == ("optimal", "certified", "False"), row
        assert row["run"] == run_key(variant, variant.solver)  # the same variant always lands in the same directory
    assert sorted(d.name for d in complete_runs(out)) == sorted(r["run"] for r in rows)
    assert leftovers(out) == []
    assert "20 of 20 certified (0 reused)" in result.stdout


def test_swept_values_are_columns(shipped):
    out, _ = shipped
    rows, _ = summary(out)
    swept = [r for r in rows if r["source"] == str(SWEEP.relative_to(ROOT))]
    assert [(float(r["object.mass"]), r["robustness.uncertainty"]) for r in swept] == [
        (m, u) for m in (0.1, 0.11, 0.14, 0.17) for u in ("none", "mass")
    ]
    assert all(r["object.mass"] == r["robustness.uncertainty"] == "" for r in rows if r not in swept)


def test_summary_equals_the_run_files(shipped):
    out, _ = shipped
    rows, table = summary(out)
    assert table["columns"] == list(rows[0])
    for row, entry in zip(rows, table["rows"]):
        run = out / row["run"]
        plan = json.loads((run / "plan.json").read_text())
        cert = json.loads((run / "certificate.json").read_text())
        record = json.loads((run / "run.json").read_text())
        assert (
            (entry["status"], entry["verdict"])
            == (record["status"], cert["verdict"])
            == (row["status"], row["verdict"])
        )
        for column, field, factor in MARGINS:
            value = plan["margins"]["worst"][field]["value"] * factor
            assert entry[column] == value and float(row[column]) == value, (row["name"], column)
        capped = ", ".join(c.label for c in margin_columns() if plan["margins"]["worst"][c.field].get("capped"))
        assert entry["capped"] == capped == row["capped"], row["name"]  # capped margins are named as such
        assert entry["iterations"] == plan["solver"]["iterations"] == int(row["iterations"])
        assert entry["solve_time [s]"] == plan["solver"]["solve_time"] == float(row["solve_time [s]"])
        assert entry["backend"] == plan["solver"]["backend"] == row["backend"]


@pytest.mark.parametrize("name", ["gear1-bilevel-mass", "peg2-bilevel-com"])
def test_margins_match_the_plans_of_compile_solve(shipped, name):
    """The batch runs the same pipeline as `compile-solve`: a plan solved in this process is the
    batch's, every margin at every knot (how the plans compare with those of earlier commits is
    tests/compile/test_reference.py's)."""
    out, _ = shipped
    rows = {r["name"]: r for r in summary(out)[1]["rows"]}
    here = solve_spec(load_specs(SPECS / f"{name}.yaml")[0]).plan
    batch_plan = json.loads((out / rows[name]["run"] / "plan.json").read_text())
    assert batch_plan["margins"] == json.loads(here.margins.model_dump_json())


def test_rerun_reuses_every_run_without_recomputing(shipped):
    out, _ = shipped
    stamps = {d.name: [(f.name, f.stat().st_mtime_ns) for f in sorted(d.iterdir())] for d in complete_runs(out)}
    result = batch(SPECS, SWEEP, "--workers", 2, "--out", out)
    assert result.returncode == 0, result.stdout + result.stderr
    rows, _ = summary(out)
    assert all(r["reused"] == "True" and r["verdict"] == "certified" for r in rows)
    assert {d.name: [(f.name, f.stat().st_mtime_ns) for f in sorted(d.iterdir())] for d in complete_runs(out)} == stamps
    assert "20 of 20 certified (20 reused)" in result.stdout
