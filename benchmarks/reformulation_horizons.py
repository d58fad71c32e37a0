r"""`aligned` against `kkt` (the default) over horizons: every shipped bilevel spec at N = 30, 120, 240.

    .venv/bin/python benchmarks/reformulation_horizons.py                 # print the table (~25 min)
    .venv/bin/python benchmarks/reformulation_horizons.py --horizons 120  # one horizon
    .venv/bin/python benchmarks/reformulation_horizons.py --jobs 1        # one solve at a time
    .venv/bin/python benchmarks/reformulation_horizons.py \
        --schedule '{"stage_iter_limit": 250, "polish_iter_limit": null}'

Compared against: the same spec with `robustness: {reformulation: kkt}`, the paper's KKT form
(eq. 16), solved with the same profile (the spec's, `pivoting`, its schedule overridden by
`--schedule`: the table in docs/reformulations.md was made with the command above). Each cell is one in-process
`pivotspec.api.solve_spec` in a fresh child process (imports excluded), `--jobs` children at a
time; the spec is the shipped one extended with `task: {horizon: N}` (every dependent default
follows). Printed per cell: status, IPOPT iterations, wall of the solve, the iterations of the
bilevel stage's homotopy stages (a stage at the profile's `stage_iter_limit` was cut there), and the
objective of (17) relative to kkt's. docs/reformulations.md quotes a run.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from solve_bench import spec_variant  # benchmarks/ is on sys.path when a script in it runs

ROOT = Path(__file__).resolve().parents[1]
SPECS = [ROOT / "specs" / f"{o}-bilevel-{k}.yaml" for o in ("gear1", "gear2", "peg1", "peg2") for k in ("mass", "com")]


def solve(path: Path, horizon: int, reformulation: str, schedule: str) -> dict:
    """One solve in a child process (`--child`); its record, or the crash."""
    variant = spec_variant(path, horizon=horizon, reformulation=reformulation)
    try:
        proc = subprocess.run(
            [sys.executable, __file__, "--child", str(variant), schedule],
            check=False,
            capture_output=True,
            text=True,
            cwd=ROOT,
        )
    finally:
        variant.unlink()
    if proc.returncode != 0:
        return {"status": f"crashed: {proc.stderr.strip().splitlines()[-1:]}"}
    return json.loads(proc.stdout.strip().splitlines()[-1])


def child(name: str, schedule: str) -> dict:
    import time

    from pivotspec.api import solve_spec
    from pivotspec.solve import load_profile
    from pivotspec.spec import load_spec

    spec = load_spec(name)
    profile = load_profile(spec.solver, schedule=json.loads(schedule))
    start = time.perf_counter()
    plan = solve_spec(spec, profile).plan
    return {
        "status": plan.status,
        "wall": time.perf_counter() - start,
        "iterations": plan.solver["iterations"],
        "objective": plan.mpec.get("objective"),
        "stages": [h["iterations"] for h in plan.solver["stages"][-1]["history"]],
    }


def main(horizons: list[int], jobs: int, schedule: str) -> int:
    cells = [(path, n, reform) for n in horizons for path in SPECS for reform in ("aligned", "kkt")]
    with ThreadPoolExecutor(jobs) as pool:
        results = dict(zip(cells, pool.map(lambda c: solve(*c, schedule), cells)))
    print(
        f"aligned against kkt (the default), same profile, schedule overrides {schedule}; {jobs} solve(s) at a time "
        f"on {os.cpu_count()} cores; times in s\n"
    )
    print(
        "| spec | N | aligned | it | s | bilevel stages | kkt | it | s | bilevel stages | objective, aligned vs kkt "
        "(relative) |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    failed = 0
    for n in horizons:
        for path in SPECS:
            a, k = results[(path, n, "aligned")], results[(path, n, "kkt")]
            failed += sum(r["status"] != "optimal" for r in (a, k))
            rel = (
                (a["objective"] - k["objective"]) / abs(k["objective"])
                if "objective" in a and "objective" in k
                else float("nan")
            )
            cols = [path.stem, str(n)]
            for r in (a, k):
                cols += [
                    r["status"],
                    str(r.get("iterations", "-")),
                    f"{r.get('wall', float('nan')):.1f}",
                    " ".join(map(str, r.get("stages", []))),
                ]
            print("| " + " | ".join(cols + [f"{rel:+.1e}"]) + " |", flush=True)
    print(f"\n{failed} of {len(cells)} solves not optimal")
    return 1 if failed else 0


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--child":
        print(json.dumps(child(sys.argv[2], sys.argv[3])))
        sys.exit(0)
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--horizons", type=int, nargs="+", default=[30, 120, 240])
    ap.add_argument("--jobs", type=int, default=2, help="solves at a time (default 2: the times then share the cores)")
    ap.add_argument("--schedule", default="{}", help="JSON overrides of the profile's schedule, e.g. stage_iter_limit")
    args = ap.parse_args()
    sys.exit(main(args.horizons, args.jobs, args.schedule))
