"""Which path reaches the best canonical plan (docs/selection.md, issue 25 item 3).

For every shipped bilevel spec (specs/ and specs/exec/) and every path to its plan, the plan's
primary score (t+ + alpha t-, from the closed-form margins), its selection value (the criterion
of the spec's rule, the default `margins`, that the selection stage minimises; lower is better), the IPOPT
iterations, the wall time of the solve in this process and the largest per-knot distance to the default path's plan
(theta in rad, p_y in mm, f_nP in N). Paths:

- `kkt/sweep` (the default pipeline, profile `pivoting`): the KKT reformulation (16), solved from
  the quasi-static sweep, the selection from the same sweep;
- `aligned/sweep`: the aligned reformulation, from the sweep;
- `kkt/benchmark` (profile `paper`), `aligned/benchmark`: the same started from the benchmark plan (13);
- `kkt/<start>`: each other start of the `multistart` profile (finger positions, angle schedules);
- `kkt/sweep, no selection` and `aligned/sweep, no selection`: the plans before the
  selection stage, for the distance between the two reformulations' primary plans.

What it compares against: the first row of each spec (the default pipeline); a path is as good when
its score is within 1e-6 relative and its selection value within 1e-9 relative.

    .venv/bin/python benchmarks/selection_paths.py [--write] [--specs GLOB ...]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT))

from doc_tables import write_between

from pivotspec.api import solve_spec
from pivotspec.pipeline.multistart import score
from pivotspec.solve import load_profile
from pivotspec.solve.profiles import Start
from pivotspec.spec import load_spec

DOC = ROOT / "docs" / "selection.md"


def edited(spec, reformulation: str, selection: str | None = None):
    """The spec with another reformulation and, if given, another selection rule (None: the spec's)."""
    data = spec.model_dump()
    data["robustness"]["reformulation"] = reformulation
    if selection is not None:
        data["robustness"]["selection"] = selection
    return type(spec).model_validate(data)


def paths(spec):
    """(label, spec, start) of every path."""
    out = [(f"{r}/{s}", edited(spec, r), Start(kind=s)) for s in ("sweep", "benchmark") for r in ("kkt", "aligned")]
    out += [
        (f"kkt/{s.name}", edited(spec, "kkt"), s)
        for s in load_profile("multistart").starts
        if s.name not in ("benchmark", "sweep")
    ]
    out += [(f"{r}/sweep, no selection", edited(spec, r, "none"), Start(kind="sweep")) for r in ("kkt", "aligned")]
    return out


def distance(a, b) -> tuple[float, float, float]:
    d = lambda f: float(np.max(np.abs(np.asarray(getattr(a.knots, f)) - np.asarray(getattr(b.knots, f)))))
    return d("theta"), 1e3 * d("p_y"), d("f_nP")


def rows_of(path: Path) -> list[str]:
    spec = load_spec(path)
    rows, first = [], None
    for label, variant, start in paths(spec):
        begin = time.perf_counter()
        plan = solve_spec(variant, start=start).plan
        wall = time.perf_counter() - begin
        first = first or plan
        sc = score(plan)
        value = plan.selection.value if plan.selection else None
        dist = distance(plan, first)
        rows.append(
            f"| {spec.name} | {label} | {plan.status} | {'' if sc is None else f'{sc:.9g}'} | "
            f"{'' if value is None else f'{value:.10g}'} "
            f"| {plan.solver.get('iterations', 0)} | {wall:.2f} | {dist[0]:.2g} | {dist[1]:.2g} | {dist[2]:.2g} |"
        )
        print(rows[-1], flush=True)
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help=f"write the table into {DOC.relative_to(ROOT)}")
    parser.add_argument("--specs", nargs="*", default=None, help="spec files (default: every shipped bilevel spec)")
    args = parser.parse_args()
    specs = (
        [Path(p) for p in args.specs]
        if args.specs
        else sorted(ROOT.glob("specs/*-bilevel-*.yaml")) + sorted(ROOT.glob("specs/exec/*-bilevel-*.yaml"))
    )
    print("compared against: the first row of each spec (kkt/sweep with selection, the default pipeline)")
    header = [
        (
            "| spec | path | status | score t+ + alpha t- | selection value | iterations | solve [s] | max dtheta "
            "[rad] | max dp_y [mm] | max df_nP [N] |"
        ),
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    print("\n".join(header))
    rows = [row for path in specs for row in rows_of(path)]
    if args.write:
        write_between(DOC, "table", header + rows)


if __name__ == "__main__":
    main()
