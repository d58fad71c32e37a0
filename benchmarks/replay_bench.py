"""Replay speed: simulated seconds per wall second, per core, with and without MCAP recording.

    .venv/bin/python benchmarks/replay_bench.py [RUN_DIR]

Each case is one whole `pivotspec replay RUN_DIR --trials 1 --workers 1` process, timed as a user
runs it (Python start, imports, scene building, simulation, trials.json); the trial's own wall
time (simulation only) is printed next to it. RUN_DIR defaults to a fresh compile-solve of
specs/gear1-bilevel-mass.yaml. Compared against the issue's target (>= 2 simulated s per wall s
per core) and the probe's figure (about 1.8 for an iiwa at 1 ms steps with logging at 100 Hz).
"""

from __future__ import annotations

import json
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
    subprocess.run(CLI + ["compile-solve", str(ROOT / "specs" / "gear1-bilevel-mass.yaml"), "--out", str(out)],
                   check=True, capture_output=True)
    return next(out.glob("gear1-bilevel-mass-*"))


def main() -> None:
    run_dir = _run_dir(sys.argv[1] if len(sys.argv) > 1 else None)
    print(f"plan: {run_dir}")
    print(f"{'finger':9} {'record':7} {'sim s':>7} {'process s':>10} {'sim/wall (process)':>19} {'sim/wall (trial)':>17} {'MCAP MB':>8}")
    for finger, record in CASES:
        args = CLI + ["replay", str(run_dir), "--trials", "1", "--workers", "1", "--finger", finger]
        mcap = Path(tempfile.mkdtemp()) / "bench.mcap"
        if record:
            args += ["--record", str(mcap)]
        t0 = time.perf_counter()
        subprocess.run(args, check=True, capture_output=True)
        wall = time.perf_counter() - t0
        trial = json.loads((run_dir / "trials.json").read_text())["trials"][0]
        size = mcap.stat().st_size / 1e6 if record else 0.0
        print(f"{finger:9} {'yes' if record else 'no':7} {trial['sim_time']:7.2f} {wall:10.2f} {trial['sim_time'] / wall:19.2f} "
              f"{trial['sim_time'] / trial['wall_time']:17.2f} {size:8.2f}")
    print("target: >= 2 simulated s per wall s per core (issue 12); probe: ~1.8 for the iiwa with logging")


if __name__ == "__main__":
    main()
