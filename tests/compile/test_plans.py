"""Solved plans of all four objects: certified, physically consistent (model.md 3.7), and the
bilevel plan never worse than the benchmark plan it starts from."""

from __future__ import annotations

import numpy as np
import pytest
from canonical_support import ROOT

from pivotspec import mechanics
from pivotspec.api import solve_spec
from pivotspec.spec import load_spec

OBJECTS = ("gear1", "gear2", "peg1", "peg2")
KINDS = ("benchmark", "bilevel-mass", "bilevel-com")
SPECS = [f"{o}-{k}" for o in OBJECTS for k in KINDS]
PRIMARY = {"mass": ("eps_plus", "eps_minus"), "com": ("r_plus", "r_minus")}


def arrays(plan):
    k = plan.knots
    return {
        name: np.asarray(getattr(k, name)) for name in ("theta", "p_y", "f_nP", "f_tP", "f_nA", "f_nB", "f_tA", "f_tB")
    }


@pytest.mark.parametrize("stem", [s for s in SPECS if "bilevel" in s])
def test_the_selected_plan_claims_only_the_held_margins(solved, stem):
    """A selected plan's `mpec` is the selection problem's: t = the held margins, a lower bound of the
    worst case (which the selection may leave above it) and y_k = t at every knot, feasible for every
    knot's LP (docs/selection.md)."""
    s = solved[stem]
    first, second = PRIMARY[s.problem.uncertainty]
    mpec, margins, held = s.plan.mpec, s.plan.margins, s.plan.selection.held
    assert mpec["stage"] == "selection" and (mpec["t_plus"], mpec["t_minus"]) == (held["plus"], held["minus"])
    for side, field in (("plus", first), ("minus", second)):
        assert all(y <= c + 1e-12 for y, c in zip(mpec[f"y_{side}"], getattr(margins, field)))
        assert mpec[f"t_{side}"] <= margins.worst[field].value + 1e-12


@pytest.mark.parametrize("stem", SPECS)
def test_plan_is_certified_by_the_solver_stage(solved, stem):
    s = solved[stem]
    assert s.plan.status == "optimal", s.plan.message
    rec = s.plan.solver["stages"][-1]["residuals"]
    assert rec["max_constraint_violation"] <= 1e-7 and rec["max_complementarity"] <= 1e-5


@pytest.mark.parametrize("stem", SPECS)
def test_equilibrium_and_friction_invariants(solved, stem):
    """model.md 3.7: equilibrium (1)+(4) at every knot, theta non-decreasing, finger cone."""
    s = solved[stem]
    prob, a = s.problem, arrays(s.plan)
    res = mechanics.equilibrium_residuals_explicit(
        prob.geom,
        a["theta"],
        a["p_y"],
        a["f_nA"],
        a["f_tA"],
        a["f_nB"],
        a["f_tB"],
        a["f_nP"],
        a["f_tP"],
        prob.mu_A,
        prob.mu_B,
        prob.mg,
    )
    assert max(np.max(np.abs(r)) for r in res) < 1e-8
    assert np.all(np.diff(a["theta"]) >= -1e-10)
    assert np.all(np.abs(a["f_tP"]) <= prob.mu_P * a["f_nP"] + 1e-8)
    assert a["theta"][0] == pytest.approx(prob.theta_start, abs=1e-12) and a["theta"][-1] == pytest.approx(
        prob.theta_goal, abs=1e-9
    )


@pytest.mark.parametrize("stem", SPECS)
def test_nominal_identities(solved, stem):
    """model.md 3.7: b1 = |D| f_nA, b2 = (1 + mu_A mu_B) f_nB, R_A = b1/|mg|, R_B = -(1-mu_B)|D| f_nB/((1+mu_A)|mg|)."""
    s = solved[stem]
    prob, a = s.problem, arrays(s.plan)
    pos = mechanics.fk(prob.geom, a["theta"], a["p_y"])
    f_x, f_y = mechanics.finger_force(a["theta"], a["f_nP"], a["f_tP"])
    absD = -mechanics.D(pos, prob.mu_A)
    b1, b2 = mechanics.mass_b(pos, f_x, f_y, prob.mu_A, prob.mg)
    R_A, R_B = mechanics.com_R(pos, f_x, f_y, prob.mu_A, prob.mg)
    w = abs(prob.mg)
    np.testing.assert_allclose(b1, absD * a["f_nA"], atol=1e-9)
    np.testing.assert_allclose(b2, (1 + prob.mu_A * prob.mu_B) * a["f_nB"], atol=1e-9)
    np.testing.assert_allclose(R_A, b1 / w, atol=1e-9)
    np.testing.assert_allclose(R_B, -(1 - prob.mu_B) * absD * a["f_nB"] / ((1 + prob.mu_A) * w), atol=1e-9)


@pytest.mark.parametrize("stem", SPECS)
def test_mass_minus_margin_and_com_plus_margin_share_contact_A(solved, stem):
    """model.md 3.7: eps-*_k C_x,k = r+*_k |mg| where C_x,k > 0 and the cap is not active."""
    s = solved[stem]
    prob, m = s.problem, s.plan.margins
    K = m.knots
    theta, p_y = np.asarray(s.plan.knots.theta)[K], np.asarray(s.plan.knots.p_y)[K]
    pos = mechanics.fk(prob.geom, theta, p_y)
    f_x, f_y = mechanics.finger_force(theta, np.asarray(s.plan.knots.f_nP)[K], np.asarray(s.plan.knots.f_tP)[K])
    capped = mechanics.cap_active(mechanics.mass_rows(pos, f_x, f_y, prob.mu_A, prob.mg, prob.caps["mass"]).minus)
    C_x, eps_minus, r_plus = pos.C_x, np.asarray(m.eps_minus, float), np.asarray(m.r_plus, float)
    free = (C_x > 1e-6) & ~capped
    np.testing.assert_allclose(
        eps_minus[capped], prob.caps["mass"], rtol=1e-12
    )  # where the cap binds, it is the margin
    assert free.any() or capped.all()
    np.testing.assert_allclose(eps_minus[free] * C_x[free], r_plus[free] * abs(prob.mg), rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("obj", OBJECTS)
@pytest.mark.parametrize("kind", ["mass", "com"])
def test_bilevel_plan_at_least_as_robust_as_benchmark(solved, obj, kind):
    """The benchmark plan is feasible for the bilevel problem, so the bilevel objective and its
    primary margin cannot be smaller (up to alpha times the change of the secondary one)."""
    bench, bilevel = solved[f"{obj}-benchmark"].plan, solved[f"{obj}-bilevel-{kind}"].plan
    alpha = solved[f"{obj}-bilevel-{kind}"].problem.alpha
    first, second = PRIMARY[kind]

    def worst(plan, name):
        return plan.margins.worst[name].value

    bench_obj = worst(bench, first) + alpha * worst(bench, second)
    primary = bilevel.selection.primary  # the bilevel optimum; the selected plan holds it (docs/selection.md)
    objective = primary["plus"] + alpha * primary["minus"]
    assert objective >= bench_obj - 1e-9
    assert worst(bilevel, first) + alpha * worst(bilevel, second) == pytest.approx(
        objective, rel=2 * bilevel.selection.slack
    )
    assert (
        worst(bilevel, first) >= worst(bench, first) - alpha * abs(worst(bilevel, second) - worst(bench, second)) - 1e-9
    )


@pytest.mark.parametrize("stem", ["gear1-bilevel-mass", "peg2-bilevel-com"])
def test_mpec_lower_levels_equal_closed_forms(stem):
    """The kkt MPEC's own lower-level values are the LP optima: y_k = closed form (1e-6), t = worst
    case (the plan of the bilevel stage itself: no selection)."""
    spec = load_spec(ROOT / "specs" / f"{stem}.yaml")
    s = solve_spec(spec.model_copy(update={"robustness": spec.robustness.model_copy(update={"selection": "none"})}))
    first, second = PRIMARY[s.problem.uncertainty]
    mpec, margins = s.plan.mpec, s.plan.margins
    assert s.problem.reformulation == "kkt" and s.plan.selection is None
    np.testing.assert_allclose(mpec["y_plus"], getattr(margins, first), atol=1e-6)
    np.testing.assert_allclose(mpec["y_minus"], getattr(margins, second), atol=1e-6)
    assert mpec["t_plus"] == pytest.approx(margins.worst[first].value, abs=1e-6)
    assert mpec["t_minus"] == pytest.approx(margins.worst[second].value, abs=1e-6)
