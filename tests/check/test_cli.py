"""`pivotspec check`: exit 0 certified, 1 failed (naming check and knot), 2 bad input (no traceback)."""

from __future__ import annotations

import json

import pytest
import typer
from typer.testing import CliRunner

from pivotspec.check import Certificate
from pivotspec.cli.check import check_command

app = typer.Typer(add_completion=False, pretty_exceptions_enable=False)
app.command("check")(check_command)


@app.callback()
def _group() -> None:
    """Keeps `check` a sub-command, as in the real CLI."""


runner = CliRunner()


def run(*args: str):
    result = runner.invoke(app, ["check", *args])
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result


@pytest.fixture
def run_dir(tmp_path, peg_plans):
    """A run directory holding a solved plan.json."""
    (tmp_path / "plan.json").write_text(peg_plans["peg2-bilevel-mass"].model_dump_json(indent=1))
    return tmp_path


def edit(run_dir, change) -> None:
    """Apply ``change`` to the JSON document of run_dir/plan.json."""
    path = run_dir / "plan.json"
    doc = json.loads(path.read_text())
    change(doc)
    path.write_text(json.dumps(doc))


def test_certified_plan_exits_0_and_writes_the_certificate(run_dir):
    result = run(str(run_dir))
    assert result.exit_code == 0, result.output
    assert "certified" in result.output and "equilibrium.moment_B" in result.output
    cert = Certificate.model_validate_json((run_dir / "certificate.json").read_text())
    assert cert.verdict == "certified"
    assert not list(run_dir.glob(".*.tmp"))  # the atomic write left no temporary file


def test_plan_file_argument_and_no_write(run_dir):
    result = run(str(run_dir / "plan.json"), "--no-write")
    assert result.exit_code == 0
    assert not (run_dir / "certificate.json").exists()


def test_tampered_plan_exits_1_naming_check_and_knot(run_dir):
    edit(run_dir, lambda d: d["knots"]["f_nA"].__setitem__(9, d["knots"]["f_nA"][9] * 1.01))
    result = run(str(run_dir))
    assert result.exit_code == 1
    assert "FAILED" in result.output and "equilibrium.force_x at knot 9" in result.output
    assert Certificate.model_validate_json((run_dir / "certificate.json").read_text()).verdict == "failed"


def test_truncated_json_exits_2(run_dir):
    path = run_dir / "plan.json"
    path.write_text(path.read_text()[:5000])
    result = run(str(run_dir))
    assert result.exit_code == 2
    assert "not valid JSON" in result.output and "line" in result.output


@pytest.mark.parametrize("change, message", [
    (lambda d: d["knots"].pop("theta"), "knots.theta: Field required"),
    (lambda d: d.pop("margins"), "margins: Field required"),
    (lambda d: d["knots"]["theta"].__setitem__(3, "0.1"), "knots.theta[3]: Input should be a valid number"),
    (lambda d: d["intervals"].__setitem__("omega", 5), "intervals.omega: Input should be a valid array"),
    (lambda d: d["knots"]["f_nB"].pop(), "knots.f_nB has 15 entries, expected 16"),
    (lambda d: d["intervals"]["p_dot_plus"].append(0.0), "intervals.p_dot_plus has 16 entries, expected 15"),
    (lambda d: d["spec"]["object"].__setitem__("mass", -1), "spec.object.peg.mass"),
    (lambda d: d["mpec"].__setitem__("t_plus", "big"), "mpec.t_plus must be a number or null"),
    (lambda d: d["knots"]["theta"].__setitem__(2, float("nan")), "theta[2] is not a finite number"),
    (lambda d: d["solver"].__setitem__("profile", "no-such-profile"), "solver profile 'no-such-profile'"),
    (lambda d: d["margins"]["worst"].pop("r_minus"), "margins.worst lacks r_minus"),
    (lambda d: d["mpec"].__setitem__("uncertainty", "com"), "mpec.uncertainty is 'com' but the spec says 'mass'"),
])  # fmt: skip
def test_bad_plan_exits_2_naming_what_is_wrong(run_dir, change, message):
    edit(run_dir, change)
    result = run(str(run_dir))
    assert result.exit_code == 2, result.output
    assert message in result.output
    assert not (run_dir / "certificate.json").exists()


def test_directory_without_plan_and_missing_file_exit_2(tmp_path):
    result = run(str(tmp_path))
    assert result.exit_code == 2 and "run directory has no plan.json" in result.output
    result = run(str(tmp_path / "nowhere.json"))
    assert result.exit_code == 2 and "no such file or directory" in result.output


def test_json_that_is_not_an_object_exits_2(tmp_path):
    (tmp_path / "plan.json").write_text("[1, 2, 3]")
    result = run(str(tmp_path))
    assert result.exit_code == 2 and "expected a JSON object" in result.output
