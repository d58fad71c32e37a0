"""Regenerate the figures of the README (`make figures`): solve the shipped gear-1 mass-robust spec
(specs/gear1-bilevel-mass.yaml) into a scratch folder, draw its report, and copy the margin figure
and the filmstrip into docs/figures/. Prints what it wrote and how long it took.

    python docs/make_figures.py [--run RUN_DIR]   # --run: draw an existing run directory instead
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

from pivotspec.api import run
from pivotspec.report import write_report
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "specs/gear1-bilevel-mass.yaml"
OUT = ROOT / "docs/figures"
SHOWN = {"report-margins": "gear1-bilevel-mass-margins", "report-filmstrip": "gear1-bilevel-mass-filmstrip"}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--run", type=Path, help="an existing run directory of the spec (skips the solve)")
    args = parser.parse_args()
    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as scratch:
        run_dir = args.run or run(load_spec(SPEC), out=Path(scratch)).path
        solved = time.perf_counter()
        write_report(run_dir, "png")
        OUT.mkdir(parents=True, exist_ok=True)
        for source, target in SHOWN.items():
            shutil.copyfile(run_dir / f"{source}.png", OUT / f"{target}.png")
            print(f"wrote {(OUT / f'{target}.png').relative_to(ROOT)} (from {run_dir.name}/{source}.png)")
    print(f"solve {solved - start:.1f} s, report {time.perf_counter() - solved:.1f} s")


if __name__ == "__main__":
    main()
