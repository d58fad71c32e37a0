"""Statics: eq. (1)+(4), the finger force, the equilibrium set and the model.md 2.3 / 3.6 numbers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from mech_data import MM, MU_A, MU_B, MU_P, OBJECTS, random_case, random_geometry
from scipy.optimize import linprog

from pivotspec.mechanics import (
    D,
    G,
    body_to_world,
    com_margins,
    equilibrium_residuals,
    equilibrium_residuals_explicit,
    finger_force,
    fk,
    h_min,
    mass_margins,
    static_force_interval,
    static_forces_at,
)


def test_D_negative_on_quarter_turn(rng):
    """model.md 1.6 item 4: D = -w (mu_A s + c) < 0 on [0, pi/2] (never zero)."""
    thetas = np.linspace(0, math.pi / 2, 201)
    for _ in range(40):
        g = random_geometry(rng)
        mu_A = rng.uniform(0, 2)
        d = D(fk(g, thetas, 0.0), mu_A)
        assert np.all(d < 0)
        assert d == pytest.approx(-g.w_wall * (mu_A * np.sin(thetas) + np.cos(thetas)), abs=1e-15)
        assert np.all(-d >= min(1.0, mu_A) * g.w_wall * (1 - 1e-12))


def test_finger_force_is_normal_plus_tangent(rng):
    """model.md 1.5: f_P = f_nP n_P + f_tP t_P with n_P = -x_B, t_P = +y_B (world)."""
    for _ in range(50):
        th, fn, ft = rng.uniform(0, math.pi / 2), rng.uniform(0, 2), rng.uniform(-2, 2)
        fx, fy = finger_force(th, fn, ft)
        x_B = np.array([math.cos(th), math.sin(th)])
        y_B = np.array([-math.sin(th), math.cos(th)])
        f = np.array([fx, fy])
        assert f @ (-x_B) == pytest.approx(fn, abs=1e-14)
        assert f @ y_B == pytest.approx(ft, abs=1e-14)


def _world_wrench(g, th, py, f_nA, f_nB, f_nP, f_tP, mu_A, mu_B, mg):
    """Independent net force and moment about B, from world vectors and a 2-D cross product.

    Friction opposes each contact point's sliding velocity (Coulomb), the velocity taken by finite
    differences of the rigid motion with theta increasing (model.md 1.3, 1.6 item 2)."""
    h = 1e-7

    def W(q, t):
        return np.array(body_to_world(g, t, *q))

    qA, qB, qC, qP = (0.0, g.w_wall), (0.0, 0.0), (g.c_x, g.c_y), (g.L, g.y_F + py)
    vA = (W(qA, th + h) - W(qA, th - h)) / (2 * h)
    vB = (W(qB, th + h) - W(qB, th - h)) / (2 * h)
    # wall normal +x, friction along the wall (y) opposing vA; floor normal +y, friction along x
    FA = np.array([f_nA, -mu_A * f_nA * np.sign(vA[1])])
    FB = np.array([-mu_B * f_nB * np.sign(vB[0]), f_nB])
    FC = np.array([0.0, mg])
    c, s = math.cos(th), math.sin(th)
    FP = f_nP * np.array([-c, -s]) + f_tP * np.array([-s, c])
    B = W(qB, th)
    net = FA + FB + FC + FP

    def cross(r, F):
        return r[0] * F[1] - r[1] * F[0]

    mom = sum(cross(W(q, th) - B, F) for q, F in ((qA, FA), (qB, FB), (qC, FC), (qP, FP)))
    return net, mom, vA, vB


def test_equilibrium_matches_independent_wrench_and_coulomb(rng):
    """model.md 1.6 items 1-2: (1a)-(1c) are force and moment (about B) balance, and (4) is Coulomb
    friction for A sliding down the wall and B sliding away from it."""
    for _ in range(60):
        g, th, py, mu_A, mu_B, mg = random_case(rng)
        th = float(np.clip(th, 0.01, math.pi / 2 - 0.01))  # strictly sliding
        f = rng.uniform(0, 2, 3).tolist() + [rng.uniform(-2, 2)]
        r = equilibrium_residuals(g, th, py, *f, mu_A, mu_B, mg)
        net, mom, vA, vB = _world_wrench(g, th, py, *f, mu_A, mu_B, mg)
        assert vA[1] < 0 and vB[0] > 0  # A moves down, B away from the wall
        assert abs(vA[0]) < 1e-6 and abs(vB[1]) < 1e-6  # and they stay on the wall / floor
        assert (r.force_x, r.force_y, r.moment_B) == pytest.approx((net[0], net[1], mom), abs=1e-9)
        # the explicit form with (4) given as separate residuals agrees
        e = equilibrium_residuals_explicit(g, th, py, f[0], mu_A * f[0], f[1], -mu_B * f[1], f[2], f[3], mu_A, mu_B, mg)
        assert tuple(e[:3]) == pytest.approx(tuple(r), abs=1e-15)
        assert e.slip_A == pytest.approx(0, abs=1e-15) and e.slip_B == pytest.approx(0, abs=1e-15)
        e2 = equilibrium_residuals_explicit(g, th, py, f[0], 0.0, f[1], 0.0, f[2], f[3], mu_A, mu_B, mg)
        assert e2.slip_A == pytest.approx(-mu_A * f[0]) and e2.slip_B == pytest.approx(mu_B * f[1])


def test_static_forces_at_solves_equilibrium(rng):
    for _ in range(100):
        g, th, py, mu_A, mu_B, mg = random_case(rng)
        f_nB = rng.uniform(0, 2 * abs(mg))
        f_nA, f_nP, f_tP = static_forces_at(g, th, py, f_nB, mu_A, mu_B, mg)
        r = equilibrium_residuals(g, th, py, f_nA, f_nB, f_nP, f_tP, mu_A, mu_B, mg)
        scale = 1 + abs(f_nA) + abs(f_nP) + abs(f_tP)
        assert np.max(np.abs(r)) < 1e-13 * scale
    # vectorised over knots
    g, m = OBJECTS["gear1"]
    th = np.linspace(0, math.pi / 2, 7)
    out = static_forces_at(g, th, g.w_F / 4, 0.05, MU_A, MU_B, m * G)
    for k in range(7):
        assert np.array([o[k] for o in out]) == pytest.approx(
            static_forces_at(g, float(th[k]), g.w_F / 4, 0.05, MU_A, MU_B, m * G), abs=1e-14
        )


def _lp_interval(g, th, py, mu_A, mu_B, mu_P, mg, f_u, f_P):
    """Independent LP: equations of model.md 2.3 written out by hand, z = (f_nA, f_nB, f_nP, f_tP)."""
    p = fk(g, th, py)
    c, s = math.cos(th), math.sin(th)
    Dv = mu_A * p.A_x - p.A_y
    A_eq = np.array([[1, -mu_B, -c, -s], [mu_A, 1, -s, c], [Dv, 0, -p.P_x * s + p.P_y * c, p.P_x * c + p.P_y * s]])
    b_eq = np.array([0, -mg, -p.C_x * mg])
    A_ub = np.array([[0, 0, -mu_P, 1], [0, 0, -mu_P, -1]])
    bounds = [(0, f_u), (0, f_u), (0, f_P), (-f_P, f_P)]
    ends = []
    for sign in (1, -1):
        res = linprog([0, sign, 0, 0], A_ub=A_ub, b_ub=[0, 0], A_eq=A_eq, b_eq=b_eq, bounds=bounds, method="highs")
        if res.status == 2:
            return None
        assert res.status == 0
        ends.append(res.x[1])
    return tuple(ends)


def test_static_force_interval_equals_linprog(rng):
    n_feasible = n_none = 0
    for _ in range(300):
        g, th, py, mu_A, mu_B, mg = random_case(rng)
        if rng.random() < 0.3:
            th = 0.0
        mu_P = rng.uniform(0.2, 1.5)
        f_u, f_P = rng.uniform(0.5, 10) * abs(mg), rng.uniform(0.5, 10) * abs(mg)
        ours = static_force_interval(g, th, py, mu_A, mu_B, mu_P, mg, f_u, f_P)
        ref = _lp_interval(g, th, py, mu_A, mu_B, mu_P, mg, f_u, f_P)
        assert (ours is None) == (ref is None), (ours, ref)
        if ours is None:
            n_none += 1
            continue
        n_feasible += 1
        assert ours == pytest.approx(ref, abs=1e-8 * abs(mg))
        # both ends are genuine equilibria inside all bounds
        for f_nB in ours:
            f_nA, f_nP, f_tP = static_forces_at(g, th, py, f_nB, mu_A, mu_B, mg)
            tol = 1e-9 * abs(mg)
            assert -tol <= f_nA <= f_u + tol and -tol <= f_nP <= f_P + tol
            assert abs(f_tP) <= min(f_P, mu_P * f_nP) + tol
    assert n_feasible > 50 and n_none > 20


@pytest.mark.parametrize(
    "name, expected_mm, decimals", [("gear1", -1.0, 1), ("gear2", -20.8, 1), ("peg1", 5.56, 2), ("peg2", -6.86, 2)]
)
def test_h_min_values_and_exactness(name, expected_mm, decimals):
    """model.md 2.3: h0 >= w_wall + mu_A L - (mu_A + mu_P)(L - c_x); checked against the exact interval."""
    g, m = OBJECTS[name]
    hm = h_min(g, MU_A, MU_P)
    # model.md's numbers are rounded to the printed decimals (gear 2: exactly -20.75 mm)
    assert abs(hm / MM - expected_mm) <= 0.5 * 10.0**-decimals + 1e-9
    mg = m * G
    big = 100 * abs(mg)  # bounds out of the way: the criterion is about the cone only
    above = static_force_interval(g, 0.0, hm + 1e-6 - g.y_F, MU_A, MU_B, MU_P, mg, big, big)
    below = static_force_interval(g, 0.0, hm - 1e-6 - g.y_F, MU_A, MU_B, MU_P, mg, big, big)
    assert above is not None and above[0] == pytest.approx(0.0, abs=1e-12)
    assert below is None
    # the paper's start p_y,0 = w_F/4 is feasible for every Table I object
    assert g.finger_height(g.w_F / 4) >= hm


@pytest.mark.parametrize(
    "name, eps_plus, r_minus_mm, tol_eps, tol_r",
    [
        ("gear1", 0.14, 1.02, 0.005, 0.005),
        ("gear2", 0.25, 1.17, 0.005, 0.005),
        ("peg1", 0.030, 0.95, 0.0005, 0.005),
        ("peg2", 0.165, 1.08, 0.0005, 0.005),
    ],
)
def test_best_initial_margins_model_3_6_item_6(name, eps_plus, r_minus_mm, tol_eps, tol_r):
    """Max f_nB at theta = 0, p_y,0 = w_F/4 gives best eps+_0 = (1 + mu_A mu_B) f_nB,max and r-_0."""
    g, m = OBJECTS[name]
    mg = m * G
    py0 = g.w_F / 4
    lo, hi = static_force_interval(g, 0.0, py0, MU_A, MU_B, MU_P, mg)
    assert lo == pytest.approx(0.0, abs=1e-12)
    _f_nA, f_nP, f_tP = static_forces_at(g, 0.0, py0, hi, MU_A, MU_B, mg)
    assert f_tP == pytest.approx(MU_P * f_nP, rel=1e-9)  # limited by the finger cone
    pos = fk(g, 0.0, py0)
    fx, fy = finger_force(0.0, f_nP, f_tP)
    ep, _ = mass_margins(pos, fx, fy, MU_A, mg)
    _, rm = com_margins(pos, fx, fy, MU_A, MU_B, mg)
    assert ep == pytest.approx((1 + MU_A * MU_B) * hi, rel=1e-12)
    assert ep == pytest.approx(eps_plus, abs=tol_eps)
    assert rm / MM == pytest.approx(r_minus_mm, abs=tol_r)
    # no other equilibrium at x_s does better: margins are monotone in f_nB along the family
    for f_nB in np.linspace(lo, hi, 5)[:-1]:
        _a, n, t = static_forces_at(g, 0.0, py0, f_nB, MU_A, MU_B, mg)
        e, _ = mass_margins(pos, *finger_force(0.0, n, t), MU_A, mg)
        assert e < ep
