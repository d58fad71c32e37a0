"""`pivotspec study mass-mismatch` end to end: the same small study, planned from nothing in two
processes with 1 and 2 BLAS threads, writes byte-identical mass-mismatch.json (issue 26), and
prints its table, verdict and speed lines."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

#: peg 1 at its true mass, benchmark and bilevel-mass: two quick plans that pair
SWEEP = f"""pivotspec: 1
extends: {ROOT / "specs/base/peg1.yaml"}
name: peg1-pair
sweep:
  robustness.uncertainty: [none, mass]
"""


def study(folder: Path, threads: int) -> subprocess.CompletedProcess:
    """The study of SWEEP in `folder` (its own run directories), 2 trials a cell, floating, default
    profile, the friction sweep at one level besides the mass cells' 0.1."""
    spec = folder / "peg1-pair.yaml"
    spec.parent.mkdir(parents=True)
    spec.write_text(SWEEP)
    env = {**os.environ, "OPENBLAS_NUM_THREADS": str(threads), "PYTHONPATH": str(ROOT)}
    args = [
        "study",
        "mass-mismatch",
        str(spec),
        "--true-mass",
        "45g",
        "--trials",
        "2",
        "--friction-trials",
        "2",
        "--fingers",
        "floating",
        "--profiles",
        "default",
        "--friction-levels",
        "0.3",
        "--out",
        str(folder / "runs"),
        "-j",
        "2",
    ]
    return subprocess.run(
        [sys.executable, "-m", "pivotspec", *args],
        check=False,
        capture_output=True,
        text=True,
        cwd=folder,
        env=env,
        timeout=300,
    )


def test_the_study_record_is_the_same_bytes_with_1_and_2_blas_threads(tmp_path):
    one, two = study(tmp_path / "one", 1), study(tmp_path / "two", 2)
    assert one.returncode == 0 and two.returncode == 0, one.stderr[-2000:] + two.stderr[-2000:]
    text = (tmp_path / "one/runs/mass-mismatch.json").read_bytes()
    assert text == (tmp_path / "two/runs/mass-mismatch.json").read_bytes()
    assert (
        str(tmp_path).encode() not in text and b"wall_time" not in text and b"per_wall" not in text
    )  # no path, no wall time
    record = json.loads(text)
    assert [(c["mu_noise"], c["trials"]) for c in record["cells"]] == [(0.1, 2), (0.3, 2)] * 2
    assert [t.get("untested") for t in record["tests"]] == [None, None]
    # the printed table, verdicts and speed
    lines = one.stdout.splitlines()
    assert any(line.startswith("peg1-pair paper: plans replayed on the 45 g part") for line in lines), one.stdout
    assert sum(line.startswith("peg1-pair paper floating default mu error ") for line in lines) == 2, one.stdout
    assert [v["line"] for v in record["verdicts"]] == [
        line for line in lines if line.startswith("peg1-pair paper floating")
    ]
    assert lines[-1].startswith("replay speed: "), one.stdout
