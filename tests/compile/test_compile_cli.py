"""`pivotspec compile-solve` and `pivotspec compile` end to end: tables, exit codes, run directories."""

from __future__ import annotations

import json
import re
from pathlib import Path

from typer.testing import CliRunner

from pivotspec.cli import app
from pivotspec.model import Plan

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


def only_run(out: Path) -> Path:
    (run,) = [p for p in out.iterdir() if not p.name.startswith(".")]
    return run


def test_compile_solve_prints_margins_and_writes_a_certified_run(tmp_path):
    result = runner.invoke(app, ["compile-solve", str(ROOT / "specs/peg2-bilevel-mass.yaml"), "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    for label in ("eps+*", "eps-*", "r+*", "r-*", "bilevel", "selection", "check: certified"):
        assert label in result.output
    run = only_run(tmp_path)
    assert sorted(p.name for p in run.iterdir()) == [
        "certificate.json",
        "plan.json",
        "report-margins.png",
        "run.json",
        "spec.yaml",
    ]
    record = json.loads((run / "run.json").read_text())
    assert record["complete"] and record["status"] == "optimal" and record["verdict"] == "certified"
    plan = Plan.model_validate_json((run / "plan.json").read_text())
    n = plan.spec["task"]["horizon"]
    assert all(
        len(getattr(plan.knots, f)) == n + 1
        for f in ("theta", "p_y", "f_nP", "f_tP", "f_nA", "f_nB", "f_tA", "f_tB", "A", "P")
    )
    assert plan.versions["pyomo"].startswith("6.11") and plan.solver["backend"] == "nl"
    # the same spec and profile map to the same run directory: a rerun replaces it atomically
    assert (
        runner.invoke(
            app, ["compile-solve", str(ROOT / "specs/peg2-bilevel-mass.yaml"), "--out", str(tmp_path)]
        ).exit_code
        == 0
    )
    assert only_run(tmp_path) == run


def test_unsolvable_spec_is_reported_failed_not_as_a_plan(tmp_path):
    # the floor cannot carry the part near theta = pi/2 with f_nB <= 1.3 N: no equilibrium there
    spec = tmp_path / "weak.yaml"
    spec.write_text(
        f"pivotspec: 1\nextends: {ROOT / 'specs/base/gear1.yaml'}\nname: weak-floor\ntask: {{limits: {{f_u: 1.3 N}}}}\n"
    )
    result = runner.invoke(app, ["compile-solve", str(spec), "--out", str(tmp_path / "runs")])
    assert result.exit_code == 1
    assert "solve failed: status infeasible" in result.output and "eps+*" not in result.output
    record = json.loads((only_run(tmp_path / "runs") / "run.json").read_text())
    assert record["status"] == "infeasible" and record["complete"]


def test_bad_spec_and_bad_profile_exit_2(tmp_path):
    assert runner.invoke(app, ["compile-solve", str(ROOT / "tests/spec/bad/zero-mass.yaml")]).exit_code == 2
    result = runner.invoke(app, ["compile-solve", str(ROOT / "specs/peg1-benchmark.yaml"), "--profile", "nosuch"])
    assert result.exit_code == 2 and "nosuch" in result.output
    result = runner.invoke(app, ["compile-solve", str(ROOT / "specs/sweeps/gear1-mass-mismatch.yaml")])
    assert result.exit_code == 2 and "sweep" in result.output


def test_unwritable_output_folder_exits_2_before_solving(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    result = runner.invoke(
        app, ["compile-solve", str(ROOT / "specs/peg1-benchmark.yaml"), "--out", str(blocker / "runs")]
    )
    assert result.exit_code == 2 and "cannot create it" in result.output and "solver" not in result.output


def test_compile_counts_and_writes_nl(tmp_path):
    nl = tmp_path / "peg1.nl"
    result = runner.invoke(app, ["compile", str(ROOT / "specs/peg1-bilevel-mass.yaml"), "--nl", str(nl)])
    assert result.exit_code == 0, result.output
    # N = 15: 2 finger pairs per interval, 4 rows x 2 directions per margin knot (kkt, mass)
    counts = {m.group(1).strip(): int(m.group(2)) for m in re.finditer(r"│ ([a-z ()]+?)\s+│\s+(\d+) │", result.output)}
    assert counts["complementarity pairs"] == 2 * 15 + 8 * 15
    assert nl.read_text().startswith("g")  # an AMPL NL header
