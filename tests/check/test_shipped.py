"""Certificates of the solved shipped specs: every check passes, every LP agrees with its closed form."""

from __future__ import annotations

import pytest
from check_support import SHIPPED

from pivotspec.check import MARGIN_TOLERANCE, SOLVERS
from pivotspec.model import MARGIN_FIELDS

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
        (kind, sign, k) for kind in MARGIN_FIELDS for sign in "+-" for k in K
    )
    for r in cert.lp:
        assert r.closed_form.status == "optimal", r
        for s in SOLVER_KEYS:
            sol = r.solvers[s]
            assert sol.status == "optimal", (r.kind, r.sign, r.knot, s, sol)
            # OSQP's polish can fail at a degenerate vertex (cap and contact A active together); its
            # eps = 1e-10 solution must then still be within the tolerance
            assert abs(sol.value - r.closed_form.value) <= MARGIN_TOLERANCE[r.kind], (r.kind, r.sign, r.knot, s)


@pytest.mark.parametrize("name", NAMES)
def test_stored_margins_are_the_lp_optima(shipped, name):
    plan, cert = shipped[name]
    for r in cert.lp:
        assert abs(r.plan - r.solvers["highs"].value) <= MARGIN_TOLERANCE[r.kind]
    for kind, (plus, minus) in MARGIN_FIELDS.items():
        for field, sign in ((plus, "+"), (minus, "-")):
            lp_worst = min(r.solvers["highs"].value for r in cert.lp if r.kind == kind and r.sign == sign)
            assert abs(plan.margins.worst[field].value - lp_worst) <= MARGIN_TOLERANCE[kind]


@pytest.mark.parametrize("name", [n for n in NAMES if "bilevel" in n])
def test_mpec_worst_case_matches_the_lp_worst_case(shipped, name):
    plan, cert = shipped[name]
    kind = plan.mpec["uncertainty"]
    assert kind == ("mass" if name.endswith("mass") else "com")
    tol = MARGIN_TOLERANCE[kind]
    for side, sign in (("plus", "+"), ("minus", "-")):
        lp_worst = min(r.solvers["highs"].value for r in cert.lp if r.kind == kind and r.sign == sign)
        gap = plan.mpec[f"t_{side}"] - lp_worst
        check = cert.check(f"mpec.t_{side}")
        assert gap <= tol, "the MPEC must never claim more than the LP worst case"
        # a selected plan's t is its held margin, a lower bound (docs/selection.md): no gap warning
        assert plan.mpec["stage"] == "selection" and check.verdict == "pass"
        assert cert.check(f"mpec.y_{side}").verdict == "pass"
    assert cert.check("mpec.t_plus").verdict == "pass"
