"""A plan that rounding cannot move (docs/selection.md, issue 25 item 2), on every shipped spec.

For every spec of specs/ and specs/exec/: the plan, and the plan of the same spec with the mass
1e-9 relative heavier (and, with --threads, the plan solved in a process with OPENBLAS_NUM_THREADS=1
against one with 2). Printed: the largest per-knot change of theta, p_y, the forces and every
margin, each in units of 1e-6 x (1 + that quantity's largest magnitude): <= 1 is "unmoved", the
bound tests/compile/test_canonical.py holds three specs to. It compares each plan against its own
spec's plan: the reference is the unperturbed solve in the same run.

    .venv/bin/python benchmarks/canonical_bench.py [--threads] [--write] [SPEC ...]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT / "tests" / "compile"))
sys.path.insert(0, str(ROOT))

from canonical_support import moved, plan_arrays
from doc_tables import write_between

from pivotspec.api import solve_spec
from pivotspec.spec import load_spec

DOC = ROOT / "docs" / "selection.md"
CHILD = """
import json, sys
sys.path.insert(0, {support!r})
from canonical_support import plan_arrays
from pivotspec.api import solve_spec
from pivotspec.spec import load_spec
print(json.dumps({{k: v.tolist() for k, v in plan_arrays(solve_spec(load_spec({spec!r})).plan).items()}}))
"""


def heavier(spec, factor: float = 1 + 1e-9):
    data = spec.model_dump()
    data["object"]["mass"] *= factor
    return type(spec).model_validate(data)


def in_process_with(threads: int, spec: Path) -> dict[str, np.ndarray]:
    """The plan's arrays from a fresh process whose OpenBLAS may use `threads` threads."""
    code = CHILD.format(support=str(ROOT / "tests" / "compile"), spec=str(spec))
    done = subprocess.run(
        [sys.executable, "-c", code],
        cwd=ROOT,
        env={**os.environ, "OPENBLAS_NUM_THREADS": str(threads)},
        capture_output=True,
        text=True,
        check=True,
    )
    return {k: np.asarray(v, dtype=float) for k, v in json.loads(done.stdout.strip().splitlines()[-1]).items()}


def row(path: Path, threads: bool) -> str:
    spec = load_spec(path)
    plan, other = solve_spec(spec).plan, solve_spec(heavier(spec)).plan
    change = moved(plan_arrays(plan), plan_arrays(other))
    worst = max(change, key=change.get)
    cells = [f"`{path.relative_to(ROOT)}`", f"{plan.status}/{other.status}", f"{change[worst]:.3g}", worst,
             "pass" if change[worst] <= 1 else "**fail**"]  # fmt: skip
    if threads:
        one, two = in_process_with(1, path), in_process_with(2, path)
        t = max(moved(one, two).values())
        cells += [f"{t:.3g}", "pass" if t <= 1 else "**fail**"]
    return "| " + " | ".join(cells) + " |"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("specs", nargs="*", help="spec files (default: specs/*.yaml and specs/exec/*-*.yaml)")
    parser.add_argument(
        "--threads", action="store_true", help="also compare OPENBLAS_NUM_THREADS 1 and 2 (two more processes per spec)"
    )
    parser.add_argument("--write", action="store_true", help=f"write the table into {DOC.relative_to(ROOT)}")
    args = parser.parse_args()
    specs = [Path(p).resolve() for p in args.specs] or sorted(ROOT.glob("specs/*.yaml")) + sorted(
        ROOT.glob("specs/exec/*-*.yaml")
    )
    print(
        "compared against: each spec's own plan, solved in the same run (1e-9 heavier mass; 1 against 2 BLAS threads)"
    )
    header = "| spec | status | 1e-9 mass: largest change / bound | where | verdict |" + (
        " 1 vs 2 BLAS threads | verdict |" if args.threads else ""
    )
    lines = [header, "|" + " --- |" * (header.count("|") - 1)]
    print("\n".join(lines))
    for path in specs:
        lines.append(row(path, args.threads))
        print(lines[-1], flush=True)
    if args.write:
        write_between(DOC, "perturbation", lines)


if __name__ == "__main__":
    main()
