"""The stacked LP re-solve (one problem per kind, direction and solver over K) equals the LPs solved one by one."""

from __future__ import annotations

import pytest

from pivotspec.check import SOLVERS, plan_problem, solve_lp
from pivotspec.check.lp import solve_lps
from pivotspec.check.margins import SIGNS, knot_lps
from pivotspec.model import uncertainty_sets

# a bilevel-mass plan (degenerate vertices: OSQP's slowest stacks), a benchmark and a 60-knot CoM plan
PLANS = ["peg1-bilevel-mass", "peg2-benchmark", "gear1-bilevel-com"]


@pytest.mark.parametrize("name", PLANS)
@pytest.mark.parametrize("solver", SOLVERS)
def test_stacked_lps_equal_the_per_lp_solves_on_every_knot_kind_and_sign(shipped, name, solver):
    plan, _ = shipped[name]
    prob = plan_problem(plan)
    for u in uncertainty_sets():
        lps = knot_lps(plan, prob, u)
        for sign in SIGNS:
            rows = [lp.rows(sign) for lp in lps]
            for k, stacked, rows_k in zip(prob.margin_knots, solve_lps(rows, solver), rows):
                alone = solve_lp(rows_k, solver)
                assert stacked.status == alone.status == "optimal", (u.name, sign, k)
                assert abs(stacked.value - alone.value) <= 1e-9, (u.name, sign, k, stacked.value - alone.value)
