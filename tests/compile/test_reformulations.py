"""`kkt` and `aligned` have the same optimal worst case (docs/reformulations.md): started from the
kkt plan, the aligned problem stays at the same worst-case margins."""

from __future__ import annotations

import dataclasses

import pytest

from pivotspec.compile import compile_problem, plan_from_model
from pivotspec.compile.initial import trajectory_from_plan
from pivotspec.solve import load_profile, solve_mpec

BILEVEL = [f"{o}-bilevel-{k}" for o in ("gear1", "gear2", "peg1", "peg2") for k in ("mass", "com")]
UNIT = {"mass": 1.0, "com": 1e3}  # compare eps in N and r in mm, both to 1e-6
PRIMARY = {"mass": ("eps_plus", "eps_minus"), "com": ("r_plus", "r_minus")}


@pytest.mark.parametrize("stem", BILEVEL)
def test_aligned_keeps_the_kkt_optimum(solved, stem):
    kkt = solved[stem]
    assert kkt.problem.reformulation == "kkt" and kkt.plan.status == "optimal"
    prob = dataclasses.replace(kkt.problem, reformulation="aligned")
    compiled = compile_problem(prob, start=trajectory_from_plan(kkt.plan))
    # start the homotopy where the kkt solve ended: the point must already be optimal
    profile = load_profile("pivoting", schedule={"eps_start": 1e-10, "eps_end": 1e-10})
    result = solve_mpec(compiled.model, profile)
    assert result.status == "optimal", result.message
    aligned = plan_from_model(compiled, status=result.status, message="", spec={}, solver={}, versions={})
    unit = UNIT[prob.uncertainty]
    first, second = (aligned.margins.worst[n].value for n in PRIMARY[prob.uncertainty])
    kkt_first, kkt_second = (kkt.plan.margins.worst[n].value for n in PRIMARY[prob.uncertainty])
    assert first * unit == pytest.approx(kkt_first * unit, abs=1e-6)
    assert aligned.mpec["objective"] * unit == pytest.approx(kkt.plan.mpec["objective"] * unit, abs=1e-6)
    # the secondary margin enters the objective times alpha, so both solves pin it only to 1e-6 / alpha
    assert second * unit == pytest.approx(kkt_second * unit, abs=1e-6 / prob.alpha)
