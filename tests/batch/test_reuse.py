"""A batch reuses a complete run directory only when its files read back whole and agree; a folder
whose files cannot be read (a FIFO, a device, JSON nested past the parser) is rerun, not a hang or
a traceback (pivotspec/batch/runs.py)."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from batch_support import PIVOTSPEC, ROOT, SPECS

from pivotspec.batch.runs import reusable
from pivotspec.spec import load_spec


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs")
    subprocess.run(
        [*PIVOTSPEC, "compile-solve", str(SPECS / "peg1-benchmark.yaml"), "--no-figures", "-o", str(out)],
        check=True,
        cwd=ROOT,
        capture_output=True,
        timeout=300,
    )
    (run,) = out.iterdir()
    return run


def _spoil(run, name: str, kind: str) -> None:
    path = run / name
    path.unlink()
    if kind == "fifo":
        os.mkfifo(path)  # no writer: a blocking read would wait forever
    elif kind == "dev-zero":
        path.symlink_to("/dev/zero")
    else:
        path.write_text("[" * 100_000 + "]" * 100_000)


@pytest.mark.parametrize("name", ["run.json", "spec.yaml", "plan.json", "certificate.json"])
@pytest.mark.parametrize("kind", ["fifo", "dev-zero", "deep-json"])
def test_an_unreadable_file_makes_the_run_invalid(run_dir, tmp_path, name, kind):
    spec = load_spec(SPECS / "peg1-benchmark.yaml")
    copy = tmp_path / run_dir.name
    subprocess.run(["cp", "-a", str(run_dir), str(copy)], check=True)
    assert reusable(copy, spec) is not None  # whole, it is reused
    _spoil(copy, name, kind)
    code = (
        "from pathlib import Path; from pivotspec.batch.runs import reusable; from pivotspec.spec import load_spec; "
        f"print(reusable(Path({str(copy)!r}), load_spec({str(SPECS / 'peg1-benchmark.yaml')!r})))"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], check=False, capture_output=True, text=True, timeout=60, cwd=ROOT
    )  # a hang fails here
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "None"
