"""Lexicographic objective and a joint box, solved and certified (docs/beyond.md, docs/joint-uncertainty.md).

Issue 13 asks the lexicographic properties for all 8 bilevel specs: that is 24 solves, so the suite
checks two (gear1-bilevel-com, peg1-bilevel-mass) and `benchmarks/beyond_bench.py` all 8. Each
plan is solved once per module."""

from __future__ import annotations

import functools
from pathlib import Path

import pytest

from pivotspec.api import solve_spec
from pivotspec.check import certify_plan, residual_tolerances
from pivotspec.check.joint import joint_checks
from pivotspec.model import plan_problem
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]
CASES = {"gear1-bilevel-com": ("r_plus", "r_minus", 1e-9), "peg1-bilevel-mass": ("eps_plus", "eps_minus", 1e-6)}
F = 0.5


def _solve(name: str, **robustness):
    spec = load_spec(ROOT / f"specs/{name}.yaml")
    solved = solve_spec(spec.model_copy(update={"robustness": spec.robustness.model_copy(update=robustness)}))
    assert solved.plan.status == "optimal", solved.plan.message
    return solved.plan


@functools.cache
def _plans(name: str):
    """(name, weighted plan, lexicographic F = 1 plan, lexicographic F = 0.5 plan), solved once."""
    lex = {"objective": "lexicographic"}
    return name, _solve(name), _solve(name, **lex, primary_fraction=1.0), _solve(name, **lex, primary_fraction=F)


@pytest.fixture(scope="module", params=list(CASES))
def plans(request):
    return _plans(request.param)


def test_lexicographic_keeps_the_primary_and_never_loses_the_secondary(plans):
    name, weighted, one, part = plans
    plus, minus, tol = CASES[name]
    w = weighted.margins.worst
    assert one.margins.worst[plus].value >= w[plus].value - tol
    assert one.margins.worst[minus].value >= w[minus].value - tol
    assert part.margins.worst[plus].value >= F * w[plus].value - tol
    # giving up half of the primary buys secondary margin (the front is not flat on these specs)
    assert part.margins.worst[minus].value > w[minus].value * 1.05


def test_both_stages_are_in_the_solver_record(plans):
    name, weighted, _, part = plans
    stages = [s["stage"] for s in part.solver["stages"]]
    assert stages == ["bilevel", "lexicographic", "selection"]
    assert [s["stage"] for s in weighted.solver["stages"]] == ["bilevel", "selection"]
    hold = part.solver["stages"][1]["primary_hold"]
    plus, _, tol = CASES[name]
    assert hold["fraction"] == F and hold["held_at"] == pytest.approx(F * hold["first_optimum"])
    assert hold["first_optimum"] == pytest.approx(
        weighted.selection.primary["plus"], abs=tol
    )  # stage 1 is the weighted solve
    assert part.margins.worst[plus].value >= hold["held_at"] - tol


def test_the_gear1_lexicographic_spec_beats_the_paper_on_both_margins_and_is_certified():
    name, _, _, part = _plans("gear1-bilevel-com")
    shipped = load_spec(ROOT / "specs/beyond/gear1-com-lexicographic.yaml")
    assert shipped.robustness == load_spec(ROOT / f"specs/{name}.yaml").robustness.model_copy(
        update={"objective": "lexicographic", "primary_fraction": F}
    )  # the fixture's plan is the shipped spec's
    w = part.margins.worst
    assert w["r_plus"].value >= 3.43e-3 and w["r_minus"].value >= 2.70e-3  # the paper's plan: 3.43 / 2.70 mm
    assert certify_plan(part).verdict == "certified"


@pytest.fixture(scope="module")
def joint():
    """The shipped gear-1 [mass, com] plan and its certificate."""
    plan = solve_spec(load_spec(ROOT / "specs/beyond/gear1-mass-com.yaml")).plan
    return plan, certify_plan(plan)


def test_the_gear1_mass_com_box_is_solved_and_certified(joint):
    plan, cert = joint
    assert plan.status == "optimal" and cert.verdict == "certified", cert.failures
    verdicts = {c.name: c.verdict for c in cert.checks}
    for name in ("joint.box", "joint.grid", "joint.vertices", "joint.axes", "joint.mpec"):
        assert verdicts[name] == "pass", name
    w = plan.margins.worst
    assert w["box_mc_r"].value > 0 and w["box_mc_eps"].value == pytest.approx(
        plan_problem(plan).ratios["mass+com"] * w["box_mc_r"].value
    )
    assert plan.mpec["t_minus"] == pytest.approx(w["box_mc_r"].value, abs=1e-9)  # the MPEC's box is the plan's


def test_a_claimed_box_larger_than_the_plan_tolerates_fails_the_check(joint):
    plan, cert = joint
    prob = plan_problem(plan)
    bigger = plan.model_copy(deep=True)
    worst = bigger.margins.worst["box_mc_r"]
    worst.value *= 1.001
    bigger.margins.box_mc_r = [v * 1.001 for v in bigger.margins.box_mc_r]
    checks = {c.name: c for c in joint_checks(bigger, prob, cert.lp, residual_tolerances("pivoting"))}
    assert checks["joint.grid"].verdict == "fail" and checks["joint.vertices"].verdict == "fail"
    # the failing knot is one the claimed box exceeds (the selection leaves many knots tied at the worst)
    k = checks["joint.grid"].knot
    assert plan.margins.box_mc_r[plan.margins.knots.index(k)] < worst.value
    assert checks["joint.box"].verdict == "fail"
