"""One knot state (issue 28): `model.margin_state` is the trajectory at the margin knots K that the
plan's margins, the checker, the report and the joint box's start point all evaluate on."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pivotspec.model import Knots, margin_state, problem_from_spec
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]


def _problem(first: int, last: int):
    spec = load_spec(ROOT / "specs" / "peg1-bilevel-mass.yaml")
    rob = spec.robustness
    knots = rob.margin_knots.model_copy(update={"first": first, "last": last})
    return problem_from_spec(spec.model_copy(update={"robustness": rob.model_copy(update={"margin_knots": knots})}))


def test_the_state_is_the_trajectory_at_K_with_fk_and_the_world_finger_force():
    prob = _problem(2, 7)
    rng = np.random.default_rng(0)
    n = prob.N + 1
    theta, p_y = rng.uniform(0.0, np.pi / 2, n), rng.uniform(0.0, prob.geom.w_F, n)
    f_nP, f_tP = rng.uniform(0.0, 5.0, n), rng.uniform(-2.0, 2.0, n)
    s = margin_state(prob, theta.tolist(), p_y.tolist(), f_nP.tolist(), f_tP.tolist())
    assert s.K == [2, 3, 4, 5, 6, 7]
    for i, k in enumerate(s.K):  # each knot by hand: FK of model.md 1.3 and R(theta) [-f_nP; f_tP] of 1.5
        c, si = np.cos(theta[k]), np.sin(theta[k])
        g = prob.geom
        h = g.y_F + p_y[k]
        assert (s.theta[i], s.p_y[i], s.f_nP[i], s.f_tP[i]) == (theta[k], p_y[k], f_nP[k], f_tP[k])
        assert s.pos.A_x[i] == pytest.approx(-g.w_wall * si, abs=1e-15)
        assert s.pos.A_y[i] == pytest.approx(g.w_wall * c, abs=1e-15)
        assert s.pos.P_x[i] == pytest.approx(c * g.L - si * h, abs=1e-15)
        assert s.pos.P_y[i] == pytest.approx(si * g.L + c * h, abs=1e-15)
        assert s.pos.C_x[i] == pytest.approx(c * g.c_x - si * g.c_y, abs=1e-15)
        assert s.f_x[i] == pytest.approx(-c * f_nP[k] - si * f_tP[k], abs=1e-12)
        assert s.f_y[i] == pytest.approx(-si * f_nP[k] + c * f_tP[k], abs=1e-12)


def test_a_plans_knots_give_the_same_state():
    prob = _problem(0, 4)
    n = prob.N + 1
    arrays = {
        name: [0.01 * k for k in range(n)] for name in ("theta", "p_y", "f_nP", "f_tP", "f_nA", "f_nB", "f_tA", "f_tB")
    }
    knots = Knots(t=[0.0] * n, **arrays, A=[(0.0, 0.0)] * n, B=[(0.0, 0.0)] * n, C=[(0.0, 0.0)] * n, P=[(0.0, 0.0)] * n)
    via_plan = knots.margin_state(prob)
    direct = margin_state(prob, arrays["theta"], arrays["p_y"], arrays["f_nP"], arrays["f_tP"])
    assert via_plan.K == direct.K == [0, 1, 2, 3, 4]
    for a, b in zip(via_plan, direct):
        np.testing.assert_array_equal(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
