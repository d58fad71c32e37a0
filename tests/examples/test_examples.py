"""The scripts of examples/ run as a user runs them (a subprocess, `--out DIR`), and what they print
is what they wrote: the margins of plan.json, a PNG figure and a table, the trials of trials.json."""

from __future__ import annotations

import csv
import json
import re
import subprocess
import sys
from pathlib import Path

from pivotspec.model import Plan

ROOT = Path(__file__).resolve().parents[2]


def _example(name: str, *args: str, cwd: Path) -> str:
    """stdout of `python examples/NAME ARGS`, run from `cwd` (not the repository: it writes nothing there)."""
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples" / name), *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    return done.stdout


def _plan(run_dir: Path) -> Plan:
    return Plan.model_validate_json((run_dir / "plan.json").read_text())


def test_edit_and_solve_prints_the_margins_of_the_plan_it_wrote(tmp_path):
    printed = _example("edit_and_solve.py", "--out", str(tmp_path / "runs"), "--mass", "0.041", cwd=tmp_path)
    run_dir = Path(re.search(r"^run directory: (.+)$", printed, re.MULTILINE).group(1))
    assert run_dir.parent == tmp_path / "runs"
    margins = {m[1]: float(m[2]) for m in re.finditer(r"^(\w+) = ([-+.\deE]+)$", printed, re.MULTILINE)}
    worst = _plan(run_dir).margins.worst
    assert margins and margins == {f: w.value for f, w in worst.items() if w.value is not None}  # repr: exact floats
    assert "certified: True" in printed
    assert json.loads((run_dir / "certificate.json").read_text())["verdict"] == "certified"
    assert _plan(run_dir).spec["object"]["mass"] == 0.041  # the edit reached the plan


def test_mass_sweep_writes_a_png_and_the_margins_of_each_plan(tmp_path):
    masses = ["0.036", "0.038"]
    printed = _example("mass_sweep.py", "--out", str(tmp_path / "sweep"), "--masses", ",".join(masses), cwd=tmp_path)
    png = tmp_path / "sweep" / "mass-sweep.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    with open(tmp_path / "sweep" / "mass-sweep.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert [float(r["mass [kg]"]) for r in rows] == [float(m) for m in masses]
    runs = [Path(p) for p in re.findall(r"certified True, (\S+)$", printed, re.MULTILINE)]
    assert len(runs) == len(masses)
    for row, run_dir in zip(rows, runs):
        worst = _plan(run_dir).margins.worst
        assert (
            float(row["eps_plus [N]"]) == worst["eps_plus"].value
            and float(row["eps_minus [N]"]) == worst["eps_minus"].value
        )
        assert _plan(run_dir).spec["object"]["mass"] == float(row["mass [kg]"]) and row["certified"] == "True"


def test_replay_trials_prints_the_trials_it_wrote(tmp_path):
    printed = _example("replay_trials.py", "--out", str(tmp_path / "runs"), "--trials", "2", cwd=tmp_path)
    trials_file = Path(re.search(r"trials: (\S+)$", printed, re.MULTILINE).group(1))
    data = json.loads(trials_file.read_text())
    assert trials_file.parent.parent == tmp_path / "runs" and data["config"]["trials"] == 2
    lines = re.findall(
        r"^seed (\d+): pivoted (\w+), as planned (\w+) \(misses: [^)]*\), reason (\w+)", printed, re.MULTILINE
    )
    assert lines == [
        (str(r["seed"]), str(r["pivoted"]), str(r["as_planned"]), str(r["reason"])) for r in data["trials"]
    ]
    planned = Plan.model_validate_json((trials_file.parent / "plan.json").read_text()).spec["object"]["mass"]
    assert data["config"]["perturbation"]["mass"] == 1.05 * planned  # replayed heavier than planned
    summary = re.search(r"^(\d+)/2 pivoted, (\d+) as planned", printed, re.MULTILINE)
    assert (int(summary[1]), int(summary[2])) == (data["summary"]["pivoted"], data["summary"]["as_planned"])
