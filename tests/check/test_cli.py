"""`pivotspec check`: exit 0 certified, 1 failed (naming check and knot), 2 bad input (no traceback)."""

from __future__ import annotations

import json
import os
import stat

import pytest
import typer
from typer.testing import CliRunner

from pivotspec.check import Certificate, write_certificate
from pivotspec.cli.check import check_command
from pivotspec.model import read_model
from pivotspec.outputfiles import write_text_atomic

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


def test_a_certificate_read_and_written_again_is_byte_identical(run_dir, tmp_path):
    """certificate.json holds the check's LP records as they are (`model.LPSolve`): read back and
    written again, not one byte moves."""
    assert run(str(run_dir)).exit_code == 0
    written = run_dir / "certificate.json"
    again = write_certificate(read_model(written, Certificate), tmp_path / "again.json")
    assert again.read_bytes() == written.read_bytes()
    assert any(r.solvers for r in Certificate.model_validate_json(written.read_text()).lp)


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


def test_the_certificate_never_replaces_a_device_a_fifo_a_link_or_the_run_s_own_files(run_dir, tmp_path_factory):
    """`-o` onto such a path exits 2 before any check and leaves it as it was: `os.replace` would
    have swapped it for a regular file (run as root, `-o /dev/full` turned /dev/full into one), and
    `-o RUN/plan.json` replaced the plan with its own certificate."""
    other = tmp_path_factory.mktemp("targets")
    fifo, link, target = other / "fifo", other / "link.json", other / "target.json"
    os.mkfifo(fifo)
    target.write_text("kept")
    link.symlink_to(target)
    (run_dir / "run.json").write_text('{"complete": true}')
    plan_bytes = (run_dir / "plan.json").read_bytes()
    cases = {
        fifo: "is not a regular file",
        link: "is a symbolic link",
        other: "is a folder",
        run_dir / "plan.json": "would replace the run directory's own plan.json",
        run_dir / "run.json": "would replace the run directory's own run.json",
    }
    for path, why in cases.items():
        result = run(str(run_dir), "-o", str(path))
        assert result.exit_code == 2, (path, result.output)
        assert f"cannot write the certificate {path}: {why}" in result.output, result.output
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode) and link.is_symlink() and target.read_text() == "kept"
    assert (run_dir / "plan.json").read_bytes() == plan_bytes and (
        run_dir / "run.json"
    ).read_text() == '{"complete": true}'
    assert not list(run_dir.glob("certificate*")) and not list(other.glob(".*.tmp"))


def test_an_atomic_write_refuses_what_is_not_a_regular_file(tmp_path):
    """The library's own guard, under every result file (run directories, summaries, figures)."""
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(OSError, match="is not a regular file"):
        write_text_atomic(fifo, "x")
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode) and sorted(p.name for p in tmp_path.iterdir()) == ["fifo"]
    assert write_text_atomic(tmp_path / "new.txt", "x").read_text() == "x"


@pytest.mark.parametrize(
    "change",
    [
        lambda d: d["knots"]["f_nP"].__setitem__(3, 1e308),  # HiGHS answered UNKNOWN: CVXPY's ValueError
        lambda d: d["knots"].update(
            f_nP=[0.0] * len(d["knots"]["f_nP"]), f_tP=[0.0] * len(d["knots"]["f_tP"])
        ),  # All-NaN slice
    ],
    ids=["a_force_of_1e308_N", "no_finger_force_at_all"],
)
def test_a_hand_edited_plan_that_crashed_the_check_is_not_certified(run_dir, change):
    edit(run_dir, change)
    result = run(str(run_dir), "--no-write")
    assert result.exit_code == 1, result.output
    assert "not certified" in result.output


def test_a_run_record_that_cannot_be_read_is_named_not_skipped(run_dir):
    (run_dir / "run.json").write_text("{bad")
    result = run(str(run_dir))
    assert result.exit_code == 0, result.output
    assert f"{run_dir / 'run.json'} is not a readable run record: its verdict was not updated" in result.output
    assert (run_dir / "run.json").read_text() == "{bad"
