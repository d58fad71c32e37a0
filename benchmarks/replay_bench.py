"""Replay speed: simulated seconds per wall second, per core, with and without MCAP recording.

    .venv/bin/python benchmarks/replay_bench.py [RUN_DIR]

Each case is one whole `pivotspec replay RUN_DIR --trials 1 --workers 1` process, timed as a user
runs it (Python start, imports, scene building, simulation, trials.json): its wall time, and its
CPU time (user + system, the per-core figure when other work shares the cores); the trial's own
wall time (scene and simulation only) is printed next to it. RUN_DIR defaults to a fresh compile-solve of
specs/gear1-bilevel-mass.yaml. Compared against the issue's target (>= 2 simulated s per wall s
per core) and the probe's figure (about 1.8 for an iiwa at 1 ms steps with logging at 100 Hz).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CLI = [sys.executable, "-m", "pivotspec"]
CASES = [("floating", False), ("floating", True), ("iiwa", False), ("iiwa", True)]


def _run_dir(arg: str | None) -> Path:
    if arg:
        return Path(arg)
    out = Path(tempfile.mkdtemp(prefix="replay-bench-"))
    subprocess.run(
        CLI + ["compile-solve", str(ROOT / "specs" / "gear1-bilevel-mass.yaml"), "--out", str(out)],
        check=True,
        capture_output=True,
    )
    return next(out.glob("gear1-bilevel-mass-*"))


def main() -> None:
    run_dir = _run_dir(sys.argv[1] if len(sys.argv) > 1 else None)
    print(f"plan: {run_dir}")
    print(f"load average before: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(
        f"{'finger':9} {'record':7} {'sim s':>7} {'wall s':>7} {'CPU s':>6} {'sim/wall':>9} {'sim/CPU':>8} "
        f"{'sim/wall (trial)':>17} {'MCAP MB':>8}"
    )
    for finger, record in CASES:
        args = CLI + ["replay", str(run_dir), "--trials", "1", "--workers", "1", "--finger", finger]
        mcap = Path(tempfile.mkdtemp()) / "bench.mcap"
        if record:
            args += ["--record", str(mcap)]
        t0, c0 = time.perf_counter(), os.times()
        subprocess.run(args, check=True, capture_output=True)
        wall, c1 = time.perf_counter() - t0, os.times()
        cpu = (c1.children_user - c0.children_user) + (c1.children_system - c0.children_system)
        trial = json.loads((run_dir / "trials.json").read_text())["trials"][0]
        size = mcap.stat().st_size / 1e6 if record else 0.0
        sim = trial["sim_time"]
        print(
            f"{finger:9} {'yes' if record else 'no':7} {sim:7.2f} {wall:7.2f} {cpu:6.2f} {sim / wall:9.2f} "
            f"{sim / cpu:8.2f} "
            f"{sim / trial['wall_time']:17.2f} {size:8.2f}"
        )
    print("target: >= 2 simulated s per wall s per core (issue 12); probe: ~1.8 for the iiwa with logging")


if __name__ == "__main__":
    main()
