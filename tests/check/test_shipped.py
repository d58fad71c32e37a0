"""Certificates of the solved shipped specs: every check passes, every LP agrees with its closed form."""

from __future__ import annotations

import pytest
from check_support import SHIPPED

from pivotspec.check import SOLVERS, margin_tolerance
from pivotspec.model import uncertainty_sets

NAMES = [p.stem for p in SHIPPED]
SOLVER_KEYS = [s.lower() for s in SOLVERS]


def test_all_twelve_shipped_specs_are_solved(shipped):
    assert len(NAMES) == 12 and set(shipped) == set(NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_shipped_plan_is_certified(shipped, name):
    plan, cert = shipped[name]
    assert plan.status == "optimal"
    assert cert.verdict == "certified", cert.failures
    assert cert.failures == [] and all(c.verdict != "fail" for c in cert.checks)
    assert cert.profile == plan.solver["profile"] == "pivoting"
    assert {"cvxpy", "osqp", "clarabel", "highspy"} <= set(cert.versions)


@pytest.mark.parametrize("name", NAMES)
def test_every_solver_matches_the_closed_form_on_every_knot_and_type(shipped, name):
    plan, cert = shipped[name]
    K = plan.margins.knots
    # every type, not only the planned one: a mass-robust plan also shows its CoM and friction margins
    assert sorted((r.kind, r.sign, r.knot) for r in cert.lp) == sorted(
        (u.name, sign, k) for u in uncertainty_sets() for sign in "+-" for k in K
    )
    for r in cert.lp:
        assert r.closed_form.status == "optimal", r
        for s in SOLVER_KEYS:
            sol = r.solvers[s]
            assert sol.status == "optimal", (r.kind, r.sign, r.knot, s, sol)
            # OSQP's polish can fail at a degenerate vertex (cap and contact A active together); its
            # eps = 1e-10 solution must then still be within the tolerance
            assert abs(sol.value - r.closed_form.value) <= margin_tolerance(r.kind).value, (r.kind, r.sign, r.knot, s)


@pytest.mark.parametrize("name", NAMES)
def test_stored_margins_are_the_lp_optima(shipped, name):
    plan, cert = shipped[name]
    for r in cert.lp:
        assert abs(r.plan - r.solvers["highs"].value) <= margin_tolerance(r.kind).value
    for u in uncertainty_sets():
        for margin, sign in zip(u.margins, "+-"):
            lp_worst = min(r.solvers["highs"].value for r in cert.lp if r.kind == u.name and r.sign == sign)
            assert abs(plan.margins.worst[margin.field].value - lp_worst) <= u.tolerance


@pytest.mark.parametrize("name", [n for n in NAMES if "bilevel" in n])
def test_mpec_worst_case_matches_the_lp_worst_case(shipped, name):
    plan, cert = shipped[name]
    kind = plan.mpec["uncertainty"]
    assert kind == ("mass" if name.endswith("mass") else "com")
    tol = margin_tolerance(kind).value
    for side, sign in (("plus", "+"), ("minus", "-")):
        lp_worst = min(r.solvers["highs"].value for r in cert.lp if r.kind == kind and r.sign == sign)
        gap = plan.mpec[f"t_{side}"] - lp_worst
        check = cert.check(f"mpec.t_{side}")
        assert gap <= tol, "the MPEC must never claim more than the LP worst case"
        # a selected plan's t is its held margin, a lower bound (docs/selection.md): no gap warning
        assert plan.mpec["stage"] == "selection" and check.verdict == "pass"
        assert cert.check(f"mpec.y_{side}").verdict == "pass"
    assert cert.check("mpec.t_plus").verdict == "pass"
