"""Regenerate the figures of the README (`make figures`): solve the shipped gear-1 mass-robust spec
(specs/gear1-bilevel-mass.yaml) and the execution-limited gear-2 calibration plan
(specs/exec/gear2-bilevel-mass.yaml) into a scratch folder, draw the first's report (margin figure,
filmstrip), replay the second once in PyBullet (`pivotspec replay RUN --trials 1 --seed 0`: floating
finger, default profile, the planned part, 6 frames: the calibrated controller does not pivot the
gear-1 plans at their planned mass, docs/replay.md) and draw its replay, and copy the figures into
docs/figures/. Prints what it wrote and how long it took.

    python docs/make_figures.py
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

from pivotspec.api import run
from pivotspec.replay import Perturbation, load_replay_profile, replay_run
from pivotspec.replay import load_run as load_replay_run
from pivotspec.report import write_report
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "specs/gear1-bilevel-mass.yaml"
REPLAYED = ROOT / "specs/exec/gear2-bilevel-mass.yaml"
OUT = ROOT / "docs/figures"
SHOWN = {"report-margins.png": "gear1-bilevel-mass-margins.png", "report-filmstrip.png": "gear1-bilevel-mass-filmstrip.png"}
SHOWN_REPLAY = {"report-replay-filmstrip.png": "exec-gear2-bilevel-mass-replay-filmstrip.png", "report-replay.gif": "exec-gear2-bilevel-mass-replay.gif"}


def main() -> None:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()
    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as scratch:
        planned, replayed_run = (run(load_spec(spec), out=Path(scratch)).path for spec in (SPEC, REPLAYED))
        solved = time.perf_counter()
        replay_run(load_replay_run(replayed_run), 1, 0, "floating", load_replay_profile("default"), Perturbation(), workers=1, frames=6)
        replayed = time.perf_counter()
        OUT.mkdir(parents=True, exist_ok=True)
        for run_dir, shown in ((planned, SHOWN), (replayed_run, SHOWN_REPLAY)):
            write_report(run_dir, "png")
            for source, target in shown.items():
                shutil.copyfile(run_dir / source, OUT / target)
                print(f"wrote {(OUT / target).relative_to(ROOT)} (from {run_dir.name}/{source})")
    print(f"solve {solved - start:.1f} s, replay {replayed - solved:.1f} s, reports {time.perf_counter() - replayed:.1f} s")


if __name__ == "__main__":
    main()
