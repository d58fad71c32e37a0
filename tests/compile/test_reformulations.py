"""`kkt` and `aligned` have the same optimal worst case (docs/reformulations.md): the whole pipeline
(benchmark stage, then the bilevel stage warm-started from it) with each reformulation reaches the
same worst-case margins, and the aligned solve needs no more than a few hundred iterations."""

from __future__ import annotations

from pathlib import Path

import pytest

from pivotspec.api import solve_spec
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]

BILEVEL = [f"{o}-bilevel-{k}" for o in ("gear1", "gear2", "peg1", "peg2") for k in ("mass", "com")]
UNIT = {"mass": 1.0, "com": 1e3}  # compare eps in N and r in mm, both to 1e-6
PRIMARY = {"mass": ("eps_plus", "eps_minus"), "com": ("r_plus", "r_minus")}


def _aligned(stem: str):
    spec = load_spec(ROOT / "specs" / f"{stem}.yaml")
    robustness = spec.robustness.model_copy(update={"reformulation": "aligned"})
    return solve_spec(spec.model_copy(update={"robustness": robustness}))


@pytest.mark.parametrize("stem", BILEVEL)
def test_aligned_reaches_the_kkt_optimum(solved, stem):
    kkt, aligned = solved[stem], _aligned(stem)
    assert kkt.problem.reformulation == "kkt" and kkt.plan.status == "optimal"
    assert aligned.problem.reformulation == "aligned" and aligned.plan.status == "optimal", aligned.plan.message
    bilevel = aligned.plan.solver["stages"][-1]
    # a bilevel stage, of either form, has no polish stage (CompiledMPEC.solver_overrides); the
    # benchmark stage it starts from keeps its polish
    assert bilevel["history"][-1]["eps"] > 0 and bilevel["iterations"] < 600, bilevel["history"]
    benchmark, kkt_bilevel = kkt.plan.solver["stages"]
    assert kkt_bilevel["history"][-1]["eps"] > 0 and benchmark["history"][-1]["eps"] == 0.0
    unit = UNIT[kkt.problem.uncertainty]
    first, second = (aligned.plan.margins.worst[n].value for n in PRIMARY[kkt.problem.uncertainty])
    kkt_first, kkt_second = (kkt.plan.margins.worst[n].value for n in PRIMARY[kkt.problem.uncertainty])
    assert first * unit == pytest.approx(kkt_first * unit, abs=1e-6)
    assert aligned.plan.mpec["objective"] * unit == pytest.approx(kkt.plan.mpec["objective"] * unit, abs=1e-6)
    # the secondary margin enters the objective times alpha, so both solves pin it only to 1e-6 / alpha
    assert second * unit == pytest.approx(kkt_second * unit, abs=1e-6 / kkt.problem.alpha)
    # y_k is feasible for its LP: never above the closed-form optimum, never below the worst case t
    for side, field in zip(("plus", "minus"), PRIMARY[kkt.problem.uncertainty]):
        y, closed = aligned.plan.mpec[f"y_{side}"], aligned.plan.margins.of(field)
        t = aligned.plan.mpec[f"t_{side}"]
        assert all(t - 1e-7 <= yk <= ck + 1e-7 for yk, ck in zip(y, closed)), side
