"""Bad batch input: each a clear message and exit 2, with nothing written (the batch folder not even created)."""

from __future__ import annotations

import socket
import subprocess
from pathlib import Path

import pytest
from batch_support import PIVOTSPEC, ROOT, SPECS, batch


def _refused(result, out, *words):
    assert result.returncode == 2, result.stdout + result.stderr
    assert "Traceback" not in result.stderr
    for word in words:
        assert word in result.stderr, result.stderr
    assert not out.exists(), "bad input must write nothing"


def test_folder_without_specs(tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    out = tmp_path / "out"
    _refused(batch(empty, "--out", out), out, f"{empty}: no spec files")


def test_sweep_over_unknown_field_and_every_other_error_before_anything_runs(tmp_path):
    bad_sweep = tmp_path / "bad-sweep.yaml"
    bad_sweep.write_text(
        f"pivotspec: 1\nextends: {SPECS / 'base/peg1.yaml'}\nname: bad-sweep\nsweep:\n  object.colour: [red, blue]\n"
    )
    bad_value = tmp_path / "bad-value.yaml"
    bad_value.write_text(f"pivotspec: 1\nextends: {SPECS / 'base/peg1.yaml'}\nname: bad-value\ntask: {{horizon: 1}}\n")
    out = tmp_path / "out"
    result = batch(SPECS / "peg1-benchmark.yaml", bad_sweep, bad_value, "--out", out)
    # both files' errors, with file:line:col, and the good spec was not run
    _refused(
        result, out, f"{bad_sweep}:5:3: sweep.object.colour: sweep over a field that does not exist", f"{bad_value}:4:"
    )


def test_unwritable_out(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    result = batch(SPECS / "peg1-benchmark.yaml", "--out", blocker / "runs")
    _refused(result, blocker / "runs", "--out", "is not a folder")


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="needs /proc (Linux)")
def test_out_that_cannot_be_created():
    """/proc takes no new folder; to root, os.access calls it writable, so only the mkdir finds out
    (that was a FileNotFoundError traceback after the workers started)."""
    out = Path("/proc/pivotspec-batch")
    _refused(batch(SPECS / "peg1-benchmark.yaml", "--out", out), out, f"--out {out}:")


def test_scheduler_that_does_not_answer(tmp_path):
    with socket.socket() as s:  # a free port on 127.0.0.1, closed again: nothing listens there
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    out = tmp_path / "out"
    result = batch(SPECS / "peg1-benchmark.yaml", "--out", out, "--scheduler", f"tcp://127.0.0.1:{port}", timeout=120)
    _refused(result, out, f"--scheduler tcp://127.0.0.1:{port}: no Dask scheduler answers there")


def test_scheduler_port_that_accepts_and_never_answers(tmp_path):
    """Dask's Client waited past 45 s on a peer that accepts the connection and says nothing."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()  # the kernel accepts connections; nobody reads or writes
        port = s.getsockname()[1]
        out = tmp_path / "out"
        result = batch(
            SPECS / "peg1-benchmark.yaml", "--out", out, "--scheduler", f"tcp://127.0.0.1:{port}", timeout=60
        )
    _refused(
        result,
        out,
        f"--scheduler tcp://127.0.0.1:{port}: no Dask scheduler answers there (TimeoutError: no answer within 5 s)",
    )


def test_missing_spec_file(tmp_path):
    out = tmp_path / "out"
    _refused(batch(tmp_path / "nope.yaml", "--out", out), out, "nope.yaml: no such file or folder")


def test_a_spec_name_no_file_system_takes_is_listed_with_the_other_problems(tmp_path):
    out, long = tmp_path / "out", tmp_path / ("a" * 300 + ".yaml")  # was OSError's traceback in is_dir()
    _refused(
        batch(long, tmp_path / "nope.yaml", "--out", out),
        out,
        f"{long}: File name too long",
        "nope.yaml: no such file or folder",
    )


def test_help_does_not_import_dask_or_the_solver_stack():
    heavy = "('dask', 'distributed', 'pyomo', 'casadi', 'cvxpy')"
    code = (
        "import sys; from pivotspec.cli import app; import pivotspec.cli.batch; "
        f"print(sorted(m for m in {heavy} if m in sys.modules))"
    )
    assert (
        subprocess.run(
            [*PIVOTSPEC[:1], "-c", code], capture_output=True, text=True, cwd=ROOT, check=True
        ).stdout.strip()
        == "[]"
    )
