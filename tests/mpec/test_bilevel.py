"""Bilevel programs with an LP lower level (built with LowerLevelLP) against the literature.

Besides the optimum, the lower-level point is re-solved independently: scipy's HiGHS LP at the
returned upper-level point must reach the same lower-level objective, and y must be feasible.
"""

import numpy as np
import pytest
from mpec_support import BACKENDS, assert_literature  # first: it puts benchmarks/ (mpec_problems) on sys.path

# isort: split
from mpec_problems import BILEVELS, INFEASIBLE_BILEVEL
from scipy.optimize import linprog

from pivotspec.solve import solve_mpec


def lower_lp_optimum(ll):
    """(optimal value in the LP's own sense, HiGHS result) of the lower LP at the current x."""
    d = ll.numeric_data()
    sign = -1.0 if d["sense"] == "max" else 1.0
    res = linprog(
        sign * np.array(d["c"]),
        A_ub=np.array(d["A"]),
        b_ub=np.array(d["b"]),
        A_eq=np.array(d["E"]) if d["E"] else None,
        b_eq=np.array(d["f"]) if d["f"] else None,
        bounds=[(None, None)] * len(d["c"]),
        method="highs",
    )
    assert res.status == 0, res.message
    return sign * res.fun, res


def assert_lower_level_optimal(ll):
    d = ll.numeric_data()
    y = np.array([v.value for v in ll.y])
    assert np.all(np.array(d["A"]) @ y <= np.array(d["b"]) + 1e-7)  # certification tolerance
    best, _ = lower_lp_optimum(ll)
    assert ll.objective_value() == pytest.approx(best, abs=1e-6 * max(1.0, abs(best)))


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("problem", BILEVELS, ids=lambda p: p.name)
def test_bilevel_optimum(problem, backend):
    inst = problem.build()
    result = solve_mpec(inst.model, "default", backend=backend)
    assert_literature(problem, inst.model, result, backend)
    for ll in inst.lower:
        assert_lower_level_optimal(ll)


@pytest.mark.parametrize("backend", BACKENDS)
def test_infeasible_bilevel(backend):
    inst = INFEASIBLE_BILEVEL.build()
    result = solve_mpec(inst.model, "default", backend=backend)
    assert result.status == "infeasible", result.message
    assert "Infeasible" in result.message


@pytest.mark.parametrize("backend", ["nl", "translator"])
def test_lower_multipliers_match_lp_duals(backend):
    """bard91 at its optimum x = 2: the lower LP's duals are unique (w = 2 on y1 + y2 >= 6)."""
    inst = next(p for p in BILEVELS if p.name == "bard91").build()
    result = solve_mpec(inst.model, "default", backend=backend)
    assert result.status == "optimal", result.message
    ll = inst.lower[0]
    _, res = lower_lp_optimum(ll)
    # HiGHS marginals are d(min value)/d b; for a min LP w_j = -marginal (see LowerLevelLP).
    assert ll.multipliers == pytest.approx(list(-res.ineqlin.marginals), abs=1e-6)
