"""`kkt` and `aligned` have the same optimal worst case (docs/reformulations.md), and since the
selection stage (docs/selection.md) the same plan: the whole pipeline (the bilevel stage from the
quasi-static sweep, then the selection from the sweep) with each reformulation reaches
the same primary optimum and, per knot, the same selected plan, where the bilevel stages alone
landed 0.66 rad apart on gear 1. The aligned bilevel stage needs no more than a few hundred
iterations."""

from __future__ import annotations

from pathlib import Path

import pytest
from canonical_support import moved, plan_arrays

from pivotspec.api import solve_spec
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]

BILEVEL = [f"{o}-bilevel-{k}" for o in ("gear1", "gear2", "peg1", "peg2") for k in ("mass", "com")]
UNIT = {"mass": 1.0, "com": 1e3}  # compare eps in N and r in mm, both to 1e-6


def _aligned(stem: str):
    spec = load_spec(ROOT / "specs" / f"{stem}.yaml")
    robustness = spec.robustness.model_copy(update={"reformulation": "aligned"})
    return solve_spec(spec.model_copy(update={"robustness": robustness}))


@pytest.mark.parametrize("stem", BILEVEL)
def test_aligned_reaches_the_kkt_optimum_and_plan(solved, stem):
    kkt, aligned = solved[stem], _aligned(stem)
    assert kkt.problem.reformulation == "kkt" and kkt.plan.status == "optimal"
    assert aligned.problem.reformulation == "aligned" and aligned.plan.status == "optimal", aligned.plan.message
    names = [s["stage"] for s in aligned.plan.solver["stages"]]
    assert names == ["bilevel", "selection"], names
    bilevel = aligned.plan.solver["stages"][0]
    assert bilevel["history"][-1]["eps"] > 0 and bilevel["iterations"] < 600, bilevel["history"]
    unit = UNIT[kkt.problem.uncertainty]
    assert aligned.plan.selection.primary["plus"] * unit == pytest.approx(
        kkt.plan.selection.primary["plus"] * unit, abs=1e-6
    )
    change = moved(plan_arrays(kkt.plan), plan_arrays(aligned.plan))
    assert max(change.values()) <= 1.0, change
