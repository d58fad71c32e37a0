"""The selection rules compared (docs/selection.md, issue 25 item 1): `none`, `effort`, `smooth` and `margins`.

On the calibration objects (gear 2 and peg 2, bilevel-mass and bilevel-com: the mass-mismatch study
uses gear 1 and peg 1, so the rule is not chosen on the plans the study then judges), for each rule:
- reproducibility: the largest per-knot change under a 1e-9 relative change of the mass, in units
  of 1e-6 x (1 + the quantity's largest magnitude) (<= 1: unmoved);
- smoothness: the largest finger-force rate |f_k+1 - f_k| / dt [N/s] and rotation-rate change
  |omega_k+1 - omega_k| / dt [rad/s^2], and the (13a) cost;
- the finger's worst margin 1 - |f_tP| / (mu_P f_nP) (docs/execution.md E6);
- the replay at the planned mass, floating finger and iiwa, default replay profile, seeded trials
  with the study's noise (friction 0.1 relative, finger force 0.05 N): trials pivoted out of --trials
  (`pivotspec compile-solve` then `pivotspec replay`, as a user runs them).
What it compares against: the `none` row of each spec (the plan before the selection rule).

    .venv/bin/python benchmarks/selection_rules.py [--trials 4] [--write]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT / "tests" / "compile"))
sys.path.insert(0, str(ROOT))

from canonical_support import moved, plan_arrays
from doc_tables import write_between

from pivotspec.api import solve_spec
from pivotspec.model import Plan
from pivotspec.spec import load_spec

SPECS = ("gear2-bilevel-mass", "gear2-bilevel-com", "peg2-bilevel-mass", "peg2-bilevel-com")
RULES = ("none", "effort", "smooth", "margins")
DOC = ROOT / "docs" / "selection.md"
PIVOTSPEC = [sys.executable, "-m", "pivotspec"]


def variant(stem: str, rule: str, mass_factor: float = 1.0):
    spec = load_spec(ROOT / "specs" / f"{stem}.yaml")
    data = spec.model_dump()
    data["robustness"]["selection"] = rule
    data["object"]["mass"] *= mass_factor
    return type(spec).model_validate(data)


def smoothness(plan: Plan, dt: float) -> tuple[float, float, float]:
    f_nP, f_tP = np.asarray(plan.knots.f_nP), np.asarray(plan.knots.f_tP)
    omega = np.asarray(plan.intervals.omega)
    force = max(np.max(np.abs(np.diff(f_nP))), np.max(np.abs(np.diff(f_tP)))) / dt
    turn = np.max(np.abs(np.diff(omega))) / dt
    cost = float(
        np.sum(
            0.1 * (np.asarray(plan.knots.theta)[:-1] - np.pi / 2) ** 2 + 0.01 * f_nP[:-1] ** 2 + 0.01 * f_tP[:-1] ** 2
        )
    )
    return float(force), float(turn), cost


def replayed(stem: str, rule: str, trials: int, finger: str, out: Path) -> str:
    """`pivotspec compile-solve` of the rule's spec file, then `pivotspec replay`: pivoted / trials."""
    spec = variant(stem, rule)
    path = out / f"{stem}-{rule}.yaml"
    data = spec.model_dump(mode="json")
    data["name"] = f"{stem}-{rule}"
    path.write_text(json.dumps(data))  # YAML is a superset of JSON
    subprocess.run(
        [*PIVOTSPEC, "compile-solve", str(path), "--out", str(out), "--no-figures"], check=True, capture_output=True
    )
    (run,) = [
        p
        for p in out.iterdir()
        if p.is_dir() and p.name.startswith(f"{stem}-{rule}-") and not p.name.endswith("uncertified")
    ]
    subprocess.run(
        [
            *PIVOTSPEC,
            "replay",
            str(run),
            "--trials",
            str(trials),
            "--finger",
            finger,
            "--frames",
            "0",
            "--force",
            "--mu-noise",
            "0.1",
            "--force-noise",
            "0.05N",
        ],
        check=True,
        capture_output=True,
    )
    summary = json.loads((run / "trials.json").read_text())["summary"]
    return f"{summary['pivoted']}/{trials}"


def row(stem: str, rule: str, trials: int, out: Path) -> str:
    plan = solve_spec(variant(stem, rule)).plan
    other = solve_spec(variant(stem, rule, 1 + 1e-9)).plan
    change = max(moved(plan_arrays(plan), plan_arrays(other)).values())
    force, turn, cost = smoothness(plan, plan.spec["task"]["dt"])
    finger = plan.margins.worst["finger_margin"].value
    replays = [replayed(stem, rule, trials, f, out) for f in ("floating", "iiwa")]
    return (
        f"| {stem} | {rule} | {change:.3g} | {force:.3g} | {turn:.3g} | {cost:.6g} | {finger:.3g} | {replays[0]} | "
        f"{replays[1]} |"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=4)
    parser.add_argument("--rules", default=",".join(RULES), help="comma-separated rules to compare")
    parser.add_argument("--write", action="store_true", help=f"write the table into {DOC.relative_to(ROOT)}")
    args = parser.parse_args()
    print("compared against: the `none` row of each spec (no selection: the plan IPOPT lands on)")
    lines = [
        (
            "| spec | rule | 1e-9 mass: change / bound | max force rate [N/s] | max omega change [rad/s^2] | "
            "(13a) cost | finger margin* "
            "| replay floating | replay iiwa |"
        ),
        "|" + " --- |" * 9,
    ]
    print("\n".join(lines))
    with tempfile.TemporaryDirectory() as tmp:
        for stem in SPECS:
            for rule in args.rules.split(","):
                lines.append(row(stem, rule, args.trials, Path(tmp)))
                print(lines[-1], flush=True)
    if args.write:
        write_between(DOC, "rules", lines)


if __name__ == "__main__":
    main()
