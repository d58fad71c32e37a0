"""Tampered plans are caught: each change to a good plan fails the certificate at the right place."""

from __future__ import annotations

import numpy as np
import pytest

from pivotspec import mechanics
from pivotspec.check import SOLVERS, PlanInputError, certify_plan, plan_problem, solve_lp
from pivotspec.check.margins import knot_lps
from pivotspec.model import Plan, closed_form_margins, problem_from_spec, uncertainty_set
from pivotspec.spec import Spec

FORCES = ("f_nP", "f_tP", "f_nA", "f_nB")
STATE_FIELDS = ("theta", "p_y", "f_nP", "f_tP", "f_nA", "f_nB", "f_tA", "f_tB", "A", "B", "C", "P")


def copy(plan: Plan) -> Plan:
    """A deep copy to tamper with."""
    return Plan.model_validate_json(plan.model_dump_json())


def failed(cert) -> dict[str, int | None]:
    """Failed check name -> its knot."""
    return {c.name: c.knot for c in cert.checks if c.verdict == "fail"}


@pytest.fixture
def good(shipped) -> Plan:
    """A copy of a solved plan whose certificate (computed once per session) passes."""
    plan, cert = shipped["peg2-bilevel-mass"]
    assert cert.verdict == "certified"
    return copy(plan)


@pytest.mark.parametrize("field", FORCES)
def test_one_percent_on_one_force_fails_equilibrium_at_that_knot(good, field):
    values = np.abs(getattr(good.knots, field))
    k = 1 + int(np.argmax(values[1:-1]))  # an interior knot where the force is large
    getattr(good.knots, field)[k] *= 1.01
    cert = certify_plan(good)
    assert cert.verdict == "failed"
    eq = {name: knot for name, knot in failed(cert).items() if name.startswith("equilibrium.")}
    assert eq and set(eq.values()) == {k}
    assert any(line.startswith("equilibrium.") and f"knot {k}:" in line for line in cert.failures)
    if field in ("f_nP", "f_tP"):  # the finger force enters the LPs: r+ = R_A no longer matches the plan
        assert failed(cert)["margins.com.plan"] == k


def test_swapping_two_knots_fails_kinematics_and_margins(good):
    i, j = 4, 9
    for field in STATE_FIELDS:
        values = getattr(good.knots, field)
        values[i], values[j] = values[j], values[i]
    cert = certify_plan(good)
    bad = failed(cert)
    assert bad["kinematics.theta_nondecreasing"] in (i, j - 1)  # theta drops after knot j-1 (or at i)
    assert bad["kinematics.theta"] in (i - 1, i, j - 1, j)
    assert bad["margins.com.plan"] in (i, j)
    assert "equilibrium.force_x" not in bad  # each knot is still a static equilibrium of its own


def test_dropping_a_knot_from_the_arrays_is_inconsistent_input(good):
    for field in type(good.knots).model_fields:
        del getattr(good.knots, field)[7]
    with pytest.raises(PlanInputError) as exc:
        certify_plan(good)
    assert any("knots.theta has 15 entries, expected 16" in p for p in exc.value.problems)


def test_dropping_a_knot_with_a_shorter_horizon_fails_kinematics(peg_plans):
    plan = copy(peg_plans["peg2-benchmark"])
    k = 7
    N = plan.spec["task"]["horizon"]
    plan.spec["task"]["horizon"] = N - 1
    plan.spec["robustness"]["margin_knots"]["last"] = N - 1
    for field in type(plan.knots).model_fields:
        del getattr(plan.knots, field)[k]
    for field in type(plan.intervals).model_fields:
        del getattr(plan.intervals, field)[k]
    prob = problem_from_spec(Spec.model_validate(plan.spec))
    plan.knots.t = [i * prob.dt for i in prob.knots]
    plan.margins = closed_form_margins(prob, plan.knots)  # honest margins: only the dynamics are wrong
    assert plan.intervals.omega[k - 1] > 0
    bad = failed(certify_plan(plan))
    assert bad["kinematics.theta"] == k - 1  # interval k-1 now spans two steps with one omega
    assert not any(name.startswith(("equilibrium.", "margins.", "lp.")) for name in bad)


@pytest.mark.parametrize("field", ["f_nA", "f_nB"])
def test_a_negative_normal_force_fails_its_bound(good, field):
    k = 6
    getattr(good.knots, field)[k] = -0.01
    cert = certify_plan(good)
    bad = failed(cert)
    assert bad[f"bounds.{field}"] == k
    assert k in {knot for name, knot in bad.items() if name.startswith("equilibrium.")}
    # the LPs see only the finger force and the state: they stay feasible
    assert all(r.solvers["osqp"].status == "optimal" for r in cert.lp if r.knot == k)


def _rebalance(plan: Plan, k: int, f_nB: float) -> None:
    """Replace knot k's forces by the static equilibrium with the given (negative) floor force."""
    prob = plan_problem(plan)
    kn = plan.knots
    f_nA, f_nP, f_tP = mechanics.static_forces_at(
        prob.geom, kn.theta[k], kn.p_y[k], f_nB, prob.mu_A, prob.mu_B, prob.mg
    )
    kn.f_nA[k], kn.f_nB[k], kn.f_nP[k], kn.f_tP[k] = f_nA, f_nB, f_nP, f_tP
    kn.f_tA[k], kn.f_tB[k] = prob.mu_A * f_nA, -prob.mu_B * f_nB  # slipping law (4)


def test_lost_floor_contact_makes_the_lower_levels_infeasible_not_zero(good):
    k = 6
    _rebalance(good, k, f_nB=-0.02)
    cert = certify_plan(good)
    bad = failed(cert)
    assert bad["bounds.f_nB"] == k
    assert not any(name.startswith("equilibrium.") for name in bad)  # re-balanced: still an equilibrium
    at_k = {(r.kind, r.sign): r for r in cert.lp if r.knot == k}
    # b2 = (1 + mu_A mu_B) f_nB < 0 loses B for eps >= 0; R_B > 0 loses B for r >= 0 (model.md 3.6 item 5)
    for key in [("mass", "+"), ("com", "-")]:
        r = at_k[key]
        assert r.closed_form.status == "infeasible" and r.closed_form.value is None
        assert {s.status for s in r.solvers.values()} == {"infeasible"}
        assert all(s.value is None for s in r.solvers.values())
    for r in at_k.values():  # every solver agrees with the closed form on every LP at this knot
        assert {s.status for s in r.solvers.values()} == {r.closed_form.status}
    assert bad["margins.mass.plan"] == k  # the stored margin (a number) now disagrees with "infeasible"
    assert cert.check("margins.mass.plan").value is None

    good.margins = closed_form_margins(plan_problem(good), good.knots)  # store the honest nulls
    assert good.margins.eps_plus[good.margins.knots.index(k)] is None
    recert = certify_plan(good)
    assert recert.check("margins.mass.plan").verdict == "pass"
    assert failed(recert)["bounds.f_nB"] == k


def test_one_infeasible_knot_is_solved_alone_and_the_others_stay_stacked(good):
    # an infeasible block would make the stacked problem of its kind and direction infeasible as a
    # whole; the check solves that knot's LP alone, so only that knot is reported infeasible
    k = 6
    _rebalance(good, k, f_nB=-0.02)
    prob = plan_problem(good)
    cert = certify_plan(good)
    rows = {r.knot: r for r in cert.lp if (r.kind, r.sign) == ("mass", "+")}
    lps = {j: lp.rows("+") for j, lp in zip(prob.margin_knots, knot_lps(good, prob, uncertainty_set("mass")))}
    for s in SOLVERS:
        assert rows[k].solvers[s.lower()].status == solve_lp(lps[k], s).status == "infeasible"
        others = [rows[j].solvers[s.lower()] for j in rows if j != k]
        assert all(o.status == "optimal" for o in others)
        assert len({o.iterations for o in others}) == 1  # one stacked solve: its iteration count on each knot
        for j in (j for j in rows if j != k):
            assert abs(rows[j].solvers[s.lower()].value - solve_lp(lps[j], s).value) <= 1e-9
