"""Failure isolation: a spec that raises in its worker, one that hits its time limit and one that is
infeasible each get their own row and status, while the others are certified; a rerun retries what
did not finish and reuses the rest."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest
from batch_support import SPECS, batch, leftovers, summary

from pivotspec.rundir import run_key
from pivotspec.spec import load_spec

TIMEOUT = (
    0.3  # s of compile-solve: less than the benchmark stage of a peg bilevel spec (~0.25 s) and its bilevel compile
)


def _spec(folder: Path, name: str, extends: Path, extra: str) -> Path:
    path = folder / f"{name}.yaml"
    path.write_text(f"pivotspec: 1\nextends: {extends}\nname: {name}\n{extra}")
    return path


def _lock(folder: Path) -> None:
    """Make a directory impossible to rename or replace, also for root (immutable attribute)."""
    if os.geteuid() == 0:
        if shutil.which("chattr") is None or subprocess.run(["chattr", "+i", str(folder)], check=False).returncode != 0:
            pytest.skip("running as root without a filesystem that supports chattr +i")
    else:
        folder.chmod(0o555)  # renaming a directory to another parent needs write access to it


def _unlock(folder: Path) -> None:
    if os.geteuid() == 0:
        subprocess.run(["chattr", "-i", str(folder)], check=True)
    else:
        folder.chmod(0o755)


def test_raise_and_infeasible_each_get_a_row(tmp_path):
    specs = tmp_path / "specs"
    specs.mkdir()
    locked = _spec(specs, "peg2-locked", SPECS / "peg2-benchmark.yaml", "")
    _spec(specs, "gear1-fu", SPECS / "base/gear1.yaml", "task: {horizon: 20, limits: {f_u: 1.3 N}}\n")
    out = tmp_path / "batch"
    # the locked spec's run directory exists (incomplete) and cannot be replaced: api.run raises when it writes
    blocked = out / run_key(load_spec(locked), "pivoting")
    blocked.mkdir(parents=True)
    _lock(blocked)
    args = (SPECS / "peg1-benchmark.yaml", SPECS / "peg2-benchmark.yaml", specs, "--out", out, "--workers", 2)
    try:
        first = batch(*args)
    finally:
        _unlock(blocked)
    assert first.returncode == 1, first.stdout + first.stderr
    rows = {r["name"]: r for r in summary(out)[1]["rows"]}
    assert {n: (r["status"], r["verdict"]) for n, r in rows.items()} == {
        "peg1-benchmark": ("optimal", "certified"),
        "peg2-benchmark": ("optimal", "certified"),
        "gear1-fu": ("infeasible", "failed"),
        "peg2-locked": ("error", None),
    }
    assert "Infeasible_Problem_Detected" in rows["gear1-fu"]["reason"] and rows["gear1-fu"]["eps_plus [N]"] is None
    assert "PermissionError" in rows["peg2-locked"]["reason"] and "rundir.py" in rows["peg2-locked"]["reason"]
    assert leftovers(out), "the failed write left its temporary directory (removed by the next batch)"

    second = batch(*args)
    assert second.returncode == 1, second.stdout + second.stderr
    again = {r["name"]: r for r in summary(out)[1]["rows"]}
    assert (again["peg2-locked"]["status"], again["peg2-locked"]["verdict"], again["peg2-locked"]["reused"]) == (
        "optimal",
        "certified",
        False,
    )
    assert all(
        again[n]["reused"] is True for n in ("peg1-benchmark", "peg2-benchmark", "gear1-fu")
    )  # infeasible is a result
    assert leftovers(out) == []


def test_ipopt_stops_at_the_time_limit_and_a_rerun_retries(tmp_path):
    """IPOPT's own wall-time limit is the first line: the run is written with status time_limit (the
    kill, the last resort, is tests/batch/test_processes.py)."""
    out = tmp_path / "batch"
    for _ in range(2):
        result = batch(SPECS / "peg1-bilevel-mass.yaml", "--out", out, "--workers", 1, "--timeout", TIMEOUT)
        assert result.returncode == 1, result.stdout + result.stderr
        (row,) = summary(out)[1]["rows"]
        assert (row["status"], row["reused"]) == ("time_limit", False)  # not reused: a rerun may give more time
        assert "time limit reached" in row["reason"]
