"""The Planner (pivotspec.pipeline): compiled once, a re-solve with new data or a new start state is
the fresh compile-solve of the edited spec, per knot (issue 27).

Both compile the same NL (the Planner's data are variables the engine pins by their bounds, the NL
presolve included), so the plans agree per knot as the reference tests hold shipped plans: every
knot's angle, finger position and forces to 1e-6 of their scale.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from pivotspec.api import solve_spec
from pivotspec.model import PlanInputError
from pivotspec.pipeline import Planner, PlanState
from pivotspec.spec import load_spec

SPEC = "specs/gear2-bilevel-mass.yaml"
KNOT_FIELDS = ("theta", "p_y", "f_nP", "f_tP", "f_nA", "f_nB")


def _edited(spec, mass=None, theta=None, p_y=None):
    obj = spec.object if mass is None else spec.object.model_copy(update={"mass": mass})
    start = spec.task.start.model_copy(update={k: v for k, v in (("theta", theta), ("p_y", p_y)) if v is not None})
    task = spec.task.model_copy(update={"start": start})
    return spec.model_copy(update={"object": obj, "task": task})


def _assert_same_plan(plan, fresh):
    assert plan.status == fresh.status == "optimal"
    for name in KNOT_FIELDS:
        a, b = np.asarray(getattr(plan.knots, name)), np.asarray(getattr(fresh.knots, name))
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-6 * (1 + np.abs(b).max()), err_msg=name)
    for side in ("eps_plus", "eps_minus"):
        assert plan.margins.worst[side].value == pytest.approx(fresh.margins.worst[side].value, abs=1e-6)


@pytest.fixture(scope="module")
def planner():
    return Planner(load_spec(SPEC))


def test_first_solve_is_the_fresh_plan(planner):
    replan = planner.solve()
    _assert_same_plan(replan.plan, solve_spec(planner.spec).plan)
    assert planner.builds == 2  # the bilevel stage and the selection stage


def test_resolve_with_a_changed_mass_is_the_fresh_plan_of_the_edited_spec(planner):
    spec = _edited(load_spec(SPEC), mass=load_spec(SPEC).object.mass * 1.1)
    replan = planner.solve(spec=spec)
    _assert_same_plan(replan.plan, solve_spec(spec).plan)
    assert replan.plan.spec["object"]["mass"] == pytest.approx(spec.object.mass)
    assert planner.builds == 2  # nothing compiled again


def test_resolve_from_a_shifted_start_is_the_fresh_plan_of_the_edited_spec(planner):
    # the start state is data; so are the bounds a spec derives from it (omega_max from the mean rate)
    spec = _edited(load_spec(SPEC), theta=math.radians(2.0), p_y=planner.problem.p_y_start + 1e-3)
    replan = planner.solve(PlanState(math.radians(2.0), planner.problem.p_y_start + 1e-3), spec=spec)
    _assert_same_plan(replan.plan, solve_spec(spec).plan)
    assert planner.builds == 2


def test_a_mass_robust_planner_rescales_its_margins_to_the_new_mass():
    # the mass-robust margins are scaled by |m g| (compile.robust). Rescaled, the Planner's NLP is the
    # fresh compile's at the new mass, and its plans are within 0.02 x the 1e-6 scale of the fresh
    # ones; compiled at 40 g and not rescaled, they were 0.3 to 0.94 x off (peg 1 at 45, 50, 32, 55 g)
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "compile"))
    from canonical_support import moved, plan_arrays

    spec = load_spec("specs/peg1-bilevel-mass.yaml")
    planner = Planner(_edited(spec, mass=0.040))
    last = planner.solve()
    for mass in (0.045, 0.032):
        edited = _edited(spec, mass=mass)
        fresh = plan_arrays(solve_spec(edited).plan)
        cold = planner.solve(spec=edited)
        last = planner.solve(spec=edited, warm=last)  # warm from the last mass, as a batch re-solves a sweep
        for replan in (cold, last):
            assert replan.ok and max(moved(plan_arrays(replan.plan), fresh).values()) <= 0.1
    assert planner.builds == 2


def test_a_benchmark_planner_re_solves_to_the_fresh_plans():
    # the benchmark's one stage (its build clears the chain's start for a bilevel stage after it).
    # A benchmark plan has no selection stage: its optimal set is not one point, and the Planner's
    # NLP (the start state pinned by bounds, not fixed and presolved away) takes another IPOPT path
    # to it, so the goal knot's forces differ from the fresh plan's by up to 4e-6 N (exec gear 2):
    # the objective, the worst margins and the motion are the fresh plan's
    spec = load_spec("specs/exec/gear2-benchmark.yaml")
    planner = Planner(spec)
    for edited in (spec, _edited(spec, mass=spec.object.mass * 1.2)):
        plan, fresh = planner.solve(spec=edited).plan, solve_spec(edited).plan
        assert plan.status == fresh.status == "optimal"
        assert plan.solver["stages"][0]["objective"] == pytest.approx(fresh.solver["stages"][0]["objective"], rel=1e-8)
        for name in ("theta", "p_y"):
            np.testing.assert_allclose(
                getattr(plan.knots, name), getattr(fresh.knots, name), rtol=0, atol=1e-6, err_msg=name
            )
        for side in ("eps_plus", "eps_minus"):
            assert plan.margins.worst[side].value == pytest.approx(fresh.margins.worst[side].value, abs=1e-6)
    assert planner.builds == 1


def test_a_later_start_knot_holds_the_state_and_drops_the_knots_before(planner):
    mpc = Planner.for_mpc(planner.solve(spec=load_spec(SPEC)).plan)
    first = mpc.solve()
    j = 20
    p_y = first.plan.knots.p_y[j]
    theta, p_y = (
        first.plan.knots.theta[j] - math.radians(1.0),
        p_y + (-1e-3 if p_y > mpc.problem.geom.w_F / 2 else 1e-3),
    )
    replan = mpc.solve(PlanState(theta, p_y, j), warm=first)
    assert replan.ok, replan.message
    assert replan.state == PlanState(theta, p_y, j)
    assert mpc.builds == 1 and replan.plan.solver["stages"][0]["iterations"] < 200
    assert replan.plan.knots.theta[j] == pytest.approx(theta, abs=1e-9)
    assert replan.plan.knots.p_y[j] == pytest.approx(p_y, abs=1e-9)
    assert replan.plan.knots.theta[-1] == pytest.approx(first.plan.knots.theta[-1], abs=1e-9)
    # the worst case over the knots left can only be at least the whole plan's
    assert replan.t_plus >= first.t_plus - 1e-6


def test_a_state_outside_the_bounds_is_clipped_to_them(planner):
    replan = planner.solve(PlanState(-0.1, -1e-3, 3), warm=planner.solve(spec=load_spec(SPEC)))
    assert replan.state == PlanState(0.0, planner.problem.edge_distance or 0.0, 3)
    with pytest.raises(ValueError, match="start knot"):
        planner.solve(PlanState(0.0, 0.0, planner.problem.N - 1))


def test_a_structure_change_is_refused(planner):
    spec = load_spec(SPEC)
    longer = spec.model_copy(update={"task": spec.task.model_copy(update={"horizon": spec.task.horizon + 2})})
    with pytest.raises(ValueError, match="beyond its data"):
        planner.solve(spec=longer)


def test_a_planner_of_a_plan_reads_it_as_every_stage_does(planner):
    """`Planner.from_plan` and `for_mpc` read the plan through `model.plan_task`: its own problem,
    and a plan whose arrays do not fit its spec is the reader's clear error, not a compile."""
    plan = planner.solve(spec=load_spec(SPEC)).plan
    assert Planner.from_plan(plan).problem == planner.problem
    short = plan.model_copy(deep=True)
    short.knots.theta.pop()
    for make in (Planner.from_plan, Planner.for_mpc):
        with pytest.raises(PlanInputError, match="knots.theta has"):
            make(short)


def test_a_time_limit_too_short_is_reported_not_planned(planner):
    replan = planner.solve(spec=load_spec(SPEC), time_limit=1e-3)
    assert not replan.ok and replan.plan is None
    assert replan.status in ("time_limit", "failed")


def test_the_compiled_certificate_is_pyomos(planner):
    """A re-solve certifies through one CasADi function of the rows (solve.certify.CompiledValues);
    at the same point it gives Pyomo's residuals, and it fails a point Pyomo fails."""
    from pivotspec.solve.certify import CompiledValues, PyomoValues, certify

    for _ in range(2):
        planner.solve(spec=load_spec(SPEC))
    prepared = planner._stages["bilevel"].prepared
    reform, tol = prepared.reform, prepared.profile.tolerances
    assert isinstance(prepared.values, CompiledValues)  # built at the second solve of the stage
    for shift in (0.0, 1e-3):
        planner._stages["bilevel"].compiled.trajectory["f_nA"][5].value += shift
        by = [
            certify(reform.clone, reform.pairs, tol, reform.user_rows, reform.user_vars, v)
            for v in (PyomoValues, prepared.values)
        ]
        assert by[0].max_constraint_violation == pytest.approx(by[1].max_constraint_violation, rel=1e-9, abs=1e-15)
        assert by[0].max_complementarity == pytest.approx(by[1].max_complementarity, rel=1e-9, abs=1e-15)
        assert (by[0].worst_constraint, by[0].ok) == (by[1].worst_constraint, by[1].ok)
    assert not by[1].ok


def test_the_certificates_compile_ahead_of_timed_re_solves():
    from pivotspec.solve.certify import CompiledValues, PyomoValues

    planner = Planner(load_spec("specs/exec/gear2-benchmark.yaml"))
    planner.solve()
    prepared = planner._stages["benchmark"].prepared
    assert prepared.values is PyomoValues  # one solve: Pyomo evaluates its certificate
    planner.compile_certificates()
    compiled = prepared.values
    assert isinstance(compiled, CompiledValues)
    planner.solve()
    assert prepared.values is compiled  # the second solve compiled nothing again
