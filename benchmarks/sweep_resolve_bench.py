"""Sweeps that re-solve (issue 27, part 4): a 20-variant mass sweep of gear1-bilevel-mass in one warm
solver process, against a fresh `pivotspec compile-solve --no-check` process of one variant.

    .venv/bin/python benchmarks/sweep_resolve_bench.py              # print the figures
    .venv/bin/python benchmarks/sweep_resolve_bench.py --fresh 3    # fresh processes timed (default 5)

In one process, as a batch solver process runs them (`pivotspec.batch.resolve`), after the imports:
- per variant, the batch's solve (`solve_variant`: re-solved on the Planner of its structure, or
  today's path where the batch falls back; how and why is printed) and the whole variant (also
  the certificate and the atomic run directory); the first variant compiles, so the medians are
  of variants 2..20;
- every variant re-solved on one Planner, cold (sweep start, whole homotopy) and warm (from the
  previous variant's solve, the final relaxation only), whatever the batch's guards say, and how
  far those plans and the batch's move from each variant's fresh compile-solve, in this process (per knot, in units
  of 1e-6 x (1 + max |value|)).
Against: `pivotspec compile-solve VARIANT --no-check --no-figures` as its own process (Python start
and imports included: what a user runs today for one variant), median of `--fresh` runs after one
not counted, and the same with the check for the whole-variant figure; and today's path in this
warm process (`api.solve_spec` of every variant, the imports paid: what the batch did before).
"""

from __future__ import annotations

import argparse
import math
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT / "tests" / "compile"))
sys.path.insert(0, str(ROOT))

from canonical_support import moved, plan_arrays
from solve_bench import whole_process

BASE = ROOT / "specs" / "gear1-bilevel-mass.yaml"
MASSES = [f"{120 + 2 * i} g" for i in range(20)]  # 120 .. 158 g around the part's 140 g


def sweep_file(folder: Path) -> Path:
    """The 20-variant mass sweep of gear1-bilevel-mass as a spec file in `folder`."""
    path = folder / "gear1-mass-resolve.yaml"
    path.write_text(
        f"pivotspec: 1\nextends: {BASE}\nname: gear1-mass-resolve\nsweep:\n  object.mass: [{', '.join(MASSES)}]\n"
    )
    return path


def in_one_process(variants, out: Path) -> dict:
    """Per variant as the batch solves it: solve and whole-variant wall times [s], how it was solved and why, its
    plan."""
    from pivotspec.batch import resolve
    from pivotspec.solve import load_profile

    rows = []
    for v in variants:
        start = time.perf_counter()
        prof = load_profile(v.profile)
        solution = resolve.solve_variant(v.spec, prof)
        solved = time.perf_counter()
        resolve.write_variant(v.spec, v.profile, prof, out, solution)
        rows.append(
            {
                "resolve": solved - start,
                "whole": time.perf_counter() - start,
                "planner": solution.planner,
                "reason": solution.reason,
                "plan": solution.plan,
            }
        )
    return {"rows": rows, "builds": sum(k.planner.builds for k in resolve._planners.values())}


def planner_sweep(variants, plans: list, warm: bool) -> dict:
    """The sweep on one new Planner, every variant re-solved on it (cold, or warm from the previous
    variant's solve), whatever the batch's guards say: its times [s] of variants 2..20 and how far
    each plan is from `plans` (the fresh ones; per knot, x the 1e-6 scale)."""
    from pivotspec.pipeline import Planner

    planner, previous, solved = Planner(variants[0].spec, variants[0].profile), None, []
    for v in variants:
        replan = planner.solve(spec=v.spec, warm=previous if warm else None)
        solved.append(replan)
        previous = replan if replan.ok else None
    gaps = [
        max(moved(plan_arrays(r.plan), plan_arrays(p)).values()) if r.ok else float("nan")
        for r, p in zip(solved, plans)
    ]
    return {"times": [r.solve_time for r in solved[1:]], "gaps": gaps[1:], "failed": sum(not r.ok for r in solved),
            "builds": planner.builds, "plans": [r.plan for r in solved]}  # fmt: skip


def fresh(spec_file: Path, runs: int, check: bool) -> list[float]:
    """Wall times [s] of `runs` fresh compile-solve processes of `spec_file`, after one not counted."""
    whole_process(spec_file, check)
    return [whole_process(spec_file, check)["wall"] for _ in range(runs)]


def _timed(fn, *args):
    """(fn(*args), its wall time [s])."""
    start = time.perf_counter()
    return fn(*args), time.perf_counter() - start


def _spread(values: list[float]) -> str:
    return f"median {statistics.median(values):.3f} s (min {min(values):.3f}, max {max(values):.3f})"


def main(runs: int) -> None:
    from pivotspec.batch import load_variants
    from pivotspec.rundir import spec_yaml

    with tempfile.TemporaryDirectory(prefix="pivotspec-sweep-") as tmp:
        folder = Path(tmp)
        variants, _ = load_variants([sweep_file(folder)])
        one = folder / "variant.yaml"
        one.write_text(spec_yaml(variants[len(variants) // 2].spec))  # 140 g: the shipped spec's mass
        measured = in_one_process(variants, folder / "runs")
        rows = measured["rows"]
        from pivotspec.api import solve_spec

        today = [
            _timed(solve_spec, v.spec, v.profile) for v in variants
        ]  # each variant's fresh compile-solve, in this process
        plans = [solved.plan for solved, _ in today]
        cold, warm = planner_sweep(variants, plans, warm=False), planner_sweep(variants, plans, warm=True)
        bare, checked = fresh(one, runs, check=False), fresh(one, runs, check=True)
    fresh_bare, fresh_checked = statistics.median(bare), statistics.median(checked)
    batch_solve = statistics.median(r["resolve"] for r in rows[1:])
    whole = statistics.median(r["whole"] for r in rows[1:])
    print(
        f"machine: {platform.machine()}, Python {platform.python_version()}; {len(variants)} variants of "
        f"{BASE.name}, masses {MASSES[0]} .. {MASSES[-1]}"
    )
    print(
        f"batch path (pivotspec.batch.resolve): planner {', '.join(r['planner'] for r in rows)}; NLPs built "
        f"{measured['builds']}"
    )
    reasons = [r["reason"] for r in rows if r["reason"]]
    print(f"  fallbacks: {len(reasons)}" + (f", e.g. {reasons[0]}" if reasons else ""))
    print(f"  solve per variant (variants 2..20): {_spread([r['resolve'] for r in rows[1:]])}")
    print(f"  whole variant in the worker (solve, check, write): median {whole:.3f} s")
    batch_gaps = [max(moved(plan_arrays(r["plan"]), plan_arrays(p)).values()) for r, p in zip(rows, plans)]
    print(
        f"  move from each variant's fresh compile-solve: median {statistics.median(batch_gaps):.3g}, max "
        f"{max(batch_gaps):.3g} x 1e-6 scale"
    )
    for name, sweep in (("cold", cold), ("warm", warm)):
        finite = [g for g in sweep["gaps"] if not math.isnan(g)]
        print(
            f"Planner re-solve, {name}, every variant on one Planner (variants 2..20): {_spread(sweep['times'])}; "
            f"{sweep['failed']} not optimal; NLPs built {sweep['builds']}; move from the fresh plan: median "
            f"{statistics.median(finite):.3g}, "
            f"max {max(finite):.3g} x 1e-6 scale"
        )
    apart = [
        max(moved(plan_arrays(w), plan_arrays(c)).values())
        for w, c in zip(warm["plans"][1:], cold["plans"][1:])
        if w and c
    ]
    print(f"warm against cold plans: largest move {max(apart):.3g} x 1e-6 scale")
    in_process = statistics.median(t for _, t in today[1:])
    print(
        f"today's path in this warm process (api.solve_spec per variant, variants 2..20): median {in_process:.3f} s; "
        f"the batch's solve / it: {batch_solve / in_process:.3f}"
    )
    print(
        f"fresh `compile-solve --no-check` process: median {fresh_bare:.3f} s of {runs} ({min(bare):.3f} .. "
        f"{max(bare):.3f})"
    )
    print(
        f"fresh `compile-solve` process (with the check): median {fresh_checked:.3f} s of {runs} ({min(checked):.3f} "
        f".. {max(checked):.3f})"
    )
    print("ratios against the fresh --no-check process (target <= 0.3):")
    print(
        f"  batch path solve {batch_solve / fresh_bare:.3f}; Planner cold "
        f"{statistics.median(cold['times']) / fresh_bare:.3f}; "
        f"Planner warm {statistics.median(warm['times']) / fresh_bare:.3f}"
    )
    print(f"ratio whole variant in the worker / fresh process with the check: {whole / fresh_checked:.3f}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--fresh", type=int, default=5, help="fresh processes timed (default 5)")
    main(parser.parse_args().fresh)
