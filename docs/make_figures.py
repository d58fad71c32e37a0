"""Regenerate the figures of the README (`make figures`): solve the shipped gear-1 mass-robust spec
(specs/gear1-bilevel-mass.yaml) into a scratch folder, replay it once in PyBullet (`pivotspec replay
RUN --trials 1 --seed 0`: floating finger, default profile, the planned part, 6 frames), draw its
report, and copy the margin figure, the filmstrip and the replay's frame filmstrip and GIF into
docs/figures/. Prints what it wrote and how long it took.

    python docs/make_figures.py [--run RUN_DIR]   # --run: a solved run directory instead (replayed in a copy)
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
OUT = ROOT / "docs/figures"
SHOWN = {"report-margins.png": "gear1-bilevel-mass-margins.png", "report-filmstrip.png": "gear1-bilevel-mass-filmstrip.png",
         "report-replay-filmstrip.png": "gear1-bilevel-mass-replay-filmstrip.png", "report-replay.gif": "gear1-bilevel-mass-replay.gif"}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--run", type=Path, help="an existing run directory of the spec (skips the solve)")
    args = parser.parse_args()
    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as scratch:
        if args.run:
            run_dir = Path(shutil.copytree(args.run, Path(scratch) / args.run.name))  # the given directory stays as it is
        else:
            run_dir = run(load_spec(SPEC), out=Path(scratch)).path
        solved = time.perf_counter()
        replay_run(load_replay_run(run_dir), 1, 0, "floating", load_replay_profile("default"), Perturbation(), workers=1, frames=6)
        replayed = time.perf_counter()
        write_report(run_dir, "png")
        OUT.mkdir(parents=True, exist_ok=True)
        for source, target in SHOWN.items():
            shutil.copyfile(run_dir / source, OUT / target)
            print(f"wrote {(OUT / target).relative_to(ROOT)} (from {run_dir.name}/{source})")
    print(f"solve {solved - start:.1f} s, replay {replayed - solved:.1f} s, report {time.perf_counter() - replayed:.1f} s")


if __name__ == "__main__":
    main()
