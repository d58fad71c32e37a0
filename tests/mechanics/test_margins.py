"""Margins: derivation checks of eqs. (7), (10), (12a), (12b) and section 4 against the equilibrium
implementation, nominal identities (model.md 3.7), closed forms = LP optimum of the rows."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from mech_data import MU_A, MU_B, MU_P, OBJECTS, random_case
from scipy.optimize import linprog

from pivotspec.mechanics import (
    D,
    G,
    binding_row,
    cap_active,
    com_margins,
    com_R,
    com_rows,
    equilibrium_residuals,
    finger_force,
    finger_margin,
    fk,
    friction_b,
    friction_margins,
    friction_rows,
    lp1d_max,
    mass_b,
    mass_margins,
    mass_rows,
    planned_finger_mu,
    slacks,
    static_force_interval,
    static_forces_at,
    stationarity,
)

# ------------------------------------------------------------------------------------------
# helpers: solve the perturbed equations with the equilibrium implementation itself
# (every residual is affine in the forces, so two/three evaluations give the exact solution)
# ------------------------------------------------------------------------------------------


def _res(g, th, py, f_nA, f_nB, fnP, ftP, mu_A, mu_B, mg):
    return np.array(equilibrium_residuals(g, th, py, f_nA, f_nB, fnP, ftP, mu_A, mu_B, mg))


def solve_moment_for_f_nA(g, th, py, fnP, ftP, mu_A, mu_B, mg):
    """f_nA from the moment equation (1c)/(6c)/(11c) alone."""
    r0 = _res(g, th, py, 0.0, 0.0, fnP, ftP, mu_A, mu_B, mg)[2]
    r1 = _res(g, th, py, 1.0, 0.0, fnP, ftP, mu_A, mu_B, mg)[2]
    return -r0 / (r1 - r0)


def solve_forces(g, th, py, fnP, ftP, mu_A, mu_B, mg):
    """(f_nA, f_nB) from the force equations (1a), (1b) alone."""
    r0 = _res(g, th, py, 0.0, 0.0, fnP, ftP, mu_A, mu_B, mg)[:2]
    M = np.column_stack([_res(g, th, py, *e, fnP, ftP, mu_A, mu_B, mg)[:2] - r0 for e in np.eye(2)])
    return np.linalg.solve(M, -r0)


def solve_sum_for_f_nB(g, th, py, f_nA, fnP, ftP, mu_A, mu_B, mg):
    """f_nB from the SUM (1a)+(1b) with f_nA given (model.md 1.6 item 7)."""

    def s(f_nB):
        r = _res(g, th, py, f_nA, f_nB, fnP, ftP, mu_A, mu_B, mg)
        return r[0] + r[1]

    return -s(0.0) / (s(1.0) - s(0.0))


def random_finger(rng, mg):
    return rng.uniform(0, 3 * abs(mg)), rng.uniform(-3 * abs(mg), 3 * abs(mg))


def row(lp, sign, name):
    return next(r for r in lp.rows(sign) if r.name == name)


def holds(r, y):
    return r.a * y <= r.b


def clear(r, y, tol=1e-10):
    return abs(r.b - r.a * y) > tol


# ------------------------------------------------------------------------------------------
# derivation checks (model.md 1.6 items 3-7, 3.1, 3.2, 4)
# ------------------------------------------------------------------------------------------


def test_mass_rows_equal_contact_conditions_eqs_7_10(rng):
    """eps enters as mg -> mg + eps; f_nA^eps from the moment eq. alone (7), f_nB^eps from the force
    eqs. alone (10).  The rows say 'contact kept' exactly when the perturbed normal force is >= 0."""
    checked = {"A+": 0, "A-": 0, "B+": 0, "B-": 0}
    for _ in range(400):
        g, th, py, mu_A, mu_B, mg = random_case(rng)
        fnP, ftP = random_finger(rng, mg)
        eps = rng.uniform(-abs(mg), abs(mg))
        pos = fk(g, th, py)
        fx, fy = finger_force(th, fnP, ftP)
        f_nA = solve_moment_for_f_nA(g, th, py, fnP, ftP, mu_A, mu_B, mg + eps)
        # eq. (7) as printed
        assert f_nA == pytest.approx(
            (-pos.C_x * (mg + eps) - (pos.P_x * fy - pos.P_y * fx)) / D(pos, mu_A), rel=1e-9, abs=1e-12
        )
        _, f_nB = solve_forces(g, th, py, fnP, ftP, mu_A, mu_B, mg + eps)
        _b1, b2 = mass_b(pos, fx, fy, mu_A, mg)
        # (10): (1 + mu_A mu_B) f_nB^eps = b2 - eps
        assert (1 + mu_A * mu_B) * f_nB == pytest.approx(b2 - eps, rel=1e-9, abs=1e-12)
        lp = mass_rows(pos, fx, fy, mu_A, mg, eps_max=math.inf)
        sign, y = ("+", eps) if eps >= 0 else ("-", -eps)
        for name, f in (("A", f_nA), ("B", f_nB)):
            r = row(lp, sign, name)
            if clear(r, y) and abs(f) > 1e-12:
                assert holds(r, y) == (f >= 0)
                checked[name + sign] += 1
    assert min(checked.values()) > 50


def test_mass_direction_of_bound_eq_8(rng):
    """(8a)/(9): C_x > 0 gives a LOWER bound eps >= eps_A on eps (heavier loses A), because D < 0."""
    g, m = OBJECTS["gear1"]
    mg = m * G
    th, py = 0.3, g.w_F / 4
    lo, hi = static_force_interval(g, th, py, MU_A, MU_B, MU_P, mg)
    _f_nA, f_nP, f_tP = static_forces_at(g, th, py, 0.5 * (lo + hi), MU_A, MU_B, mg)
    pos = fk(g, th, py)
    fx, fy = finger_force(th, f_nP, f_tP)
    assert pos.C_x > 0
    eps_A = (pos.P_y * fx - pos.P_x * fy - pos.C_x * mg) / pos.C_x
    assert eps_A < 0
    for eps in (eps_A - 1e-3, eps_A + 1e-3):
        fa = solve_moment_for_f_nA(g, th, py, f_nP, f_tP, MU_A, MU_B, mg + eps)
        assert (fa >= 0) == (eps >= eps_A)
    # the closed form "-" margin is exactly -eps_A without the cap, min(-eps_A, |mg|) with it
    _, em = mass_margins(pos, fx, fy, MU_A, mg, eps_max=math.inf)
    assert em == pytest.approx(-eps_A, rel=1e-12)
    _, em_cap = mass_margins(pos, fx, fy, MU_A, mg)
    assert em_cap == pytest.approx(min(-eps_A, abs(mg)), rel=1e-12)


def _shift_com(g, th, r):
    """Geometry whose CoM is moved by r along world x at angle th (body shift (r c, -r s))."""
    return dataclasses.replace(g, c_x=g.c_x + r * math.cos(th), c_y=g.c_y - r * math.sin(th))


def test_com_rows_equal_contact_conditions_eqs_12a_12b(rng):
    """CoM shift r in world x.  f_nA^r from (11c) alone; f_nB^r from the SUM (11a)+(11b) with that
    f_nA^r (model.md 1.6 item 7).  Rows 'contact kept' <=> perturbed normal force >= 0."""
    checked = {"A+": 0, "A-": 0, "B+": 0, "B-": 0, "B11b": 0}
    for _ in range(400):
        g, th, py, mu_A, mu_B, mg = random_case(rng)
        mu_A = max(mu_A, 0.05)
        fnP, ftP = random_finger(rng, mg)
        r = rng.uniform(-0.05, 0.05)
        gr = _shift_com(g, th, r)
        pos, pos_r = fk(g, th, py), fk(gr, th, py)
        assert pos_r.C_x - pos.C_x == pytest.approx(r, abs=1e-15)
        assert pos_r.C_y == pytest.approx(pos.C_y, abs=1e-15)
        fx, fy = finger_force(th, fnP, ftP)
        f_nA = solve_moment_for_f_nA(gr, th, py, fnP, ftP, mu_A, mu_B, mg)
        f_nB = solve_sum_for_f_nB(gr, th, py, f_nA, fnP, ftP, mu_A, mu_B, mg)
        # the two force equations solved jointly do not see r at all (why the sum is used)
        assert solve_forces(gr, th, py, fnP, ftP, mu_A, mu_B, mg) == pytest.approx(
            solve_forces(g, th, py, fnP, ftP, mu_A, mu_B, mg), abs=1e-12
        )
        lp = com_rows(pos, fx, fy, mu_A, mu_B, mg)
        sign, y = ("+", r) if r >= 0 else ("-", -r)
        for name, f in (("A", f_nA), ("B", f_nB)):
            rw = row(lp, sign, name)
            if clear(rw, y) and abs(f) > 1e-12:
                assert holds(rw, y) == (f >= 0)
                checked[name + sign] += 1
        # option "11b": f_nB from (11b) alone with f_nA^r: f_nB = -mg - f_y - mu_A f_nA
        f_nB_11b = -mg - fy - mu_A * f_nA
        _, R_B = com_R(pos, fx, fy, mu_A, mg, variant="11b")
        if abs(r - R_B) > 1e-10 and abs(f_nB_11b) > 1e-12:
            assert (r >= R_B) == (f_nB_11b >= 0)
            checked["B11b"] += 1
    assert min(checked.values()) > 50


def test_11a_alone_gives_no_lower_bound_on_r(rng):
    """Finding for docs/mechanics.md: with f_nA^r from (11c), (11a) alone gives
    f_nB^r = (f_nA^r + f_x)/mu_B, which DEcreases with r: it bounds r from above only
    (r <= (b1 + |D| f_x)/|mg|) and can never supply the lower bound (12b)."""
    for _ in range(100):
        g, th, py, mu_A, mu_B, mg = random_case(rng)
        mu_B = max(mu_B, 0.05)
        fnP, ftP = random_finger(rng, mg)
        pos = fk(g, th, py)
        fx, fy = finger_force(th, fnP, ftP)
        b1, _ = mass_b(pos, fx, fy, mu_A, mg)
        bound = (b1 + (-D(pos, mu_A)) * fx) / abs(mg)
        vals = []
        for r in (bound - 0.01, bound + 0.01):
            gr = _shift_com(g, th, r)
            f_nA = solve_moment_for_f_nA(gr, th, py, fnP, ftP, mu_A, mu_B, mg)
            vals.append((f_nA + fx) / mu_B)
        assert vals[0] > 0 > vals[1]


def test_friction_rows_section_4(rng):
    """pivotspec's extension: mu_A -> mu_A + delta_A in all three equations (moment alone for f_nA,
    forces alone for f_nB); mu_B -> mu_B + delta_B costs no contact."""
    checked = {"A+": 0, "A-": 0, "B+": 0, "B-": 0}
    for _ in range(400):
        g, th, py, mu_A, mu_B, mg = random_case(rng)
        th = max(th, 0.05)
        fnP, ftP = random_finger(rng, mg)
        pos = fk(g, th, py)
        fx, fy = finger_force(th, fnP, ftP)
        b1, b2 = mass_b(pos, fx, fy, mu_A, mg)
        absD, b2f = friction_b(pos, fx, fy, mu_A, mg)
        assert b2f == b2 and absD == pytest.approx(-D(pos, mu_A))
        lp = friction_rows(pos, fx, fy, mu_A, mg, delta_max=math.inf)
        # contact A: wide range of delta so that the (normally idle) row A is exercised
        dA = rng.uniform(-mu_A - 1 / math.tan(th) - 2, 2)
        f_nA = solve_moment_for_f_nA(g, th, py, fnP, ftP, mu_A + dA, mu_B, mg)
        assert f_nA == pytest.approx(b1 / (absD + dA * g.w_wall * math.sin(th)), rel=1e-9)
        sign, y = ("+", dA) if dA >= 0 else ("-", -dA)
        rw = row(lp, sign, "A")
        if b1 > 1e-9 and clear(rw, y):  # the row presumes the nominal keeps A (b1 >= 0)
            assert holds(rw, y) == (f_nA > 0)
            checked["A" + sign] += 1
        # contact B: physical range delta >= -mu_A (so 1 + (mu_A + delta) mu_B > 0)
        dB = rng.uniform(-mu_A, 1.0)
        _, f_nB = solve_forces(g, th, py, fnP, ftP, mu_A + dB, mu_B, mg)
        assert (1 + (mu_A + dB) * mu_B) * f_nB == pytest.approx(b2 + dB * fx, rel=1e-9, abs=1e-12)
        sign, y = ("+", dB) if dB >= 0 else ("-", -dB)
        rw = row(lp, sign, "B")
        if clear(rw, y):
            assert holds(rw, y) == (f_nB >= 0)
            checked["B" + sign] += 1
        # floor friction: f_nA unchanged, (1 + mu_A (mu_B + d)) f_nB = b2
        d = rng.uniform(-mu_B, 1.0)
        assert solve_moment_for_f_nA(g, th, py, fnP, ftP, mu_A, mu_B + d, mg) == pytest.approx(
            solve_moment_for_f_nA(g, th, py, fnP, ftP, mu_A, mu_B, mg), rel=1e-12, abs=1e-14
        )
        _, fB = solve_forces(g, th, py, fnP, ftP, mu_A, mu_B + d, mg)
        assert (1 + mu_A * (mu_B + d)) * fB == pytest.approx(b2, rel=1e-9, abs=1e-12)
    assert min(checked.values()) > 30


# ------------------------------------------------------------------------------------------
# nominal identities (model.md 3.1, 3.2, 3.7)
# ------------------------------------------------------------------------------------------


def equilibrium_points(rng, n, theta=None):
    """Random feasible static equilibria: (g, th, py, mu_A, mu_B, mg, pos, fx, fy, f_nA, f_nB)."""
    pts = []
    while len(pts) < n:
        g, th, py, mu_A, mu_B, mg = random_case(rng)
        if theta is not None:
            th = theta(g, rng)
        iv = static_force_interval(g, th, py, mu_A, mu_B, rng.uniform(0.3, 1.5), mg)
        if iv is None:
            continue
        f_nB = rng.uniform(*iv)
        f_nA, f_nP, f_tP = static_forces_at(g, th, py, f_nB, mu_A, mu_B, mg)
        pts.append((g, th, py, mu_A, mu_B, mg, fk(g, th, py), *finger_force(th, f_nP, f_tP), f_nA, f_nB))
    return pts


def test_nominal_identities_3_7(rng):
    for g, th, py, mu_A, mu_B, mg, pos, fx, fy, f_nA, f_nB in equilibrium_points(rng, 200):
        absD = -D(pos, mu_A)
        b1, b2 = mass_b(pos, fx, fy, mu_A, mg)
        R_A, R_B = com_R(pos, fx, fy, mu_A, mg)
        assert mass_rows(pos, fx, fy, mu_A, mg).terms == {"b1": b1, "b2": b2}
        assert com_rows(pos, fx, fy, mu_A, mu_B, mg).terms == {"R_A": R_A, "R_B": R_B}
        assert b1 == pytest.approx(absD * f_nA, abs=1e-12)
        assert b2 == pytest.approx((1 + mu_A * mu_B) * f_nB, abs=1e-12)
        assert R_A == pytest.approx(b1 / abs(mg), abs=1e-12)
        assert R_B == pytest.approx(-(1 - mu_B) * absD * f_nB / ((1 + mu_A) * abs(mg)), abs=1e-12)
        _, R_B11b = com_R(pos, fx, fy, mu_A, mg, variant="11b")
        assert R_B11b == pytest.approx(-absD * f_nB / (mu_A * abs(mg)), abs=1e-9)
        # eps = 0 feasible for every LP at a feasible nominal point
        for lp in (
            mass_rows(pos, fx, fy, mu_A, mg),
            com_rows(pos, fx, fy, mu_A, mu_B, mg),
            friction_rows(pos, fx, fy, mu_A, mg),
        ):
            for sign in "+-":
                assert all(s >= -1e-12 for s in slacks(lp.rows(sign), 0.0))
        # 3.7: eps- C_x = r+ |mg| when C_x > 0 and the cap is not active
        em = mass_margins(pos, fx, fy, mu_A, mg)[1]
        rp = com_margins(pos, fx, fy, mu_A, mu_B, mg)[0]
        if pos.C_x > 0 and not cap_active(mass_rows(pos, fx, fy, mu_A, mg).minus):
            assert em * pos.C_x == pytest.approx(rp * abs(mg), abs=1e-12)


def test_com_rejects_mu_B_ge_1():
    g, m = OBJECTS["gear1"]
    pos = fk(g, 0.2, 0.005)
    with pytest.raises(ValueError, match="mu_B < 1"):
        com_rows(pos, -1.0, 0.5, 0.3, 1.0, m * G)
    com_rows(pos, -1.0, 0.5, 0.3, 1.0, m * G, variant="11b")  # allowed


# ------------------------------------------------------------------------------------------
# closed forms = LP optimum of the rows (scipy linprog), incl. C_x < 0 and C_x = 0
# ------------------------------------------------------------------------------------------


def linprog_max(rows):
    """max y s.t. a_j y <= b_j with HiGHS; returns (value | nan | inf, duals w >= 0)."""
    A = np.array([[float(r.a)] for r in rows])
    b = np.array([float(r.b) for r in rows])
    res = linprog([-1.0], A_ub=A, b_ub=b, bounds=[(None, None)], method="highs")
    if res.status == 2:
        return math.nan, None
    if res.status == 3:
        return math.inf, None
    assert res.status == 0
    return res.x[0], -res.ineqlin.marginals


#: each type's rows and closed forms with a cap: (rows, margins) of (pos, fx, fy, mu_A, mu_B, mg, cap)
TYPES = {
    "mass": (lambda pos, fx, fy, mu_A, mu_B, mg, cap: mass_rows(pos, fx, fy, mu_A, mg, eps_max=cap),
             lambda pos, fx, fy, mu_A, mu_B, mg, cap: mass_margins(pos, fx, fy, mu_A, mg, eps_max=cap)),
    "com": (lambda pos, fx, fy, mu_A, mu_B, mg, cap: com_rows(pos, fx, fy, mu_A, mu_B, mg, r_max=cap),
            lambda pos, fx, fy, mu_A, mu_B, mg, cap: com_margins(pos, fx, fy, mu_A, mu_B, mg, r_max=cap)),
    "friction": (lambda pos, fx, fy, mu_A, mu_B, mg, cap: friction_rows(pos, fx, fy, mu_A, mg, delta_max=cap),
                 lambda pos, fx, fy, mu_A, mu_B, mg, cap: friction_margins(pos, fx, fy, mu_A, mg, delta_max=cap)),
}  # fmt: skip


def _agree(x, y, tol):
    if math.isnan(y):
        return math.isnan(x)
    if math.isinf(y):
        return math.isinf(x)
    return abs(x - y) <= tol * max(1.0, abs(y))


def check_point(pos, fx, fy, mu_A, mu_B, mg, counts):
    for kind, (rows_of, margins_of) in TYPES.items():
        for cap in (None, math.inf):
            lp = rows_of(pos, fx, fy, mu_A, mu_B, mg, cap)
            cf = margins_of(pos, fx, fy, mu_A, mu_B, mg, cap)
            for sign, value in zip("+-", cf):
                rows = lp.rows(sign)
                ref, w = linprog_max(rows)
                assert _agree(value, ref, 1e-9), (kind, sign, cap, value, ref)
                assert _agree(lp1d_max(rows), ref, 1e-9)
                counts["nan" if math.isnan(ref) else "inf" if math.isinf(ref) else "finite"] += 1
                if w is not None:  # KKT (16): stationarity and complementarity with the LP duals
                    assert abs(stationarity(rows, w)) < 1e-9
                    s = slacks(rows, ref)
                    assert max(abs(wj * sj) for wj, sj in zip(w, s)) < 1e-9
                    j = binding_row(rows)
                    assert abs(rows[j].b - rows[j].a * ref) < 1e-9 * max(1, abs(ref))


def test_closed_forms_equal_linprog_on_equilibria(rng):
    counts = {"nan": 0, "inf": 0, "finite": 0}
    n_neg = n_cap = 0
    late = lambda g, rng: rng.uniform(math.atan2(g.c_x, g.c_y), math.pi / 2)
    pts = equilibrium_points(rng, 40) + equilibrium_points(rng, 40, theta=late)
    for g, th, py, mu_A, mu_B, mg, pos, fx, fy, f_nA, f_nB in pts:
        check_point(pos, fx, fy, mu_A, mu_B, mg, counts)
        if pos.C_x < 0:
            n_neg += 1
            lp = mass_rows(pos, fx, fy, mu_A, mg)
            # "-" LP unbounded without the cap: the cap sets eps- = |mg| (model.md 3.6 item 1)
            assert cap_active(lp.minus)
            assert mass_margins(pos, fx, fy, mu_A, mg)[1] == pytest.approx(abs(mg))
            assert math.isinf(mass_margins(pos, fx, fy, mu_A, mg, eps_max=math.inf)[1])
            n_cap += 1
        # C_x = 0 exactly (multiplied form (9), model.md 3.6 item 2)
        p0 = pos._replace(C_x=0.0)
        check_point(p0, fx, fy, mu_A, mu_B, mg, counts)
        ep, em = mass_margins(p0, fx, fy, mu_A, mg, eps_max=math.inf)
        b1, b2 = mass_b(p0, fx, fy, mu_A, mg)
        if b1 >= 0 and b2 >= 0:
            assert ep == pytest.approx(b2) and math.isinf(em)
    assert n_neg > 25 and n_cap > 25 and counts["inf"] > 25 and counts["finite"] > 200


def test_closed_forms_equal_linprog_off_equilibrium(rng):
    """Arbitrary finger forces: includes infeasible lower levels (nominal lost a contact) -> nan."""
    counts = {"nan": 0, "inf": 0, "finite": 0}
    for _ in range(100):
        g, th, py, mu_A, mu_B, mg = random_case(rng)
        fnP, ftP = random_finger(rng, mg)
        check_point(fk(g, th, py), *finger_force(th, fnP, ftP), mu_A, mu_B, mg, counts)
    assert counts["nan"] > 40 and counts["finite"] > 40


def test_closed_forms_vectorised(rng):
    g, m = OBJECTS["gear1"]
    mg = m * G
    th = np.linspace(0, math.pi / 2, 61)
    py = np.full_like(th, g.w_F / 4)
    f_nP = np.full_like(th, 1.1)
    f_tP = np.full_like(th, 0.5)
    pos = fk(g, th, py)
    fx, fy = finger_force(th, f_nP, f_tP)
    vec = [
        mass_margins(pos, fx, fy, MU_A, mg),
        com_margins(pos, fx, fy, MU_A, MU_B, mg),
        friction_margins(pos, fx, fy, MU_A, mg),
    ]
    for k in range(61):
        pk = fk(g, float(th[k]), float(py[k]))
        fk_ = finger_force(float(th[k]), 1.1, 0.5)
        sc = [
            mass_margins(pk, *fk_, MU_A, mg),
            com_margins(pk, *fk_, MU_A, MU_B, mg),
            friction_margins(pk, *fk_, MU_A, mg),
        ]
        for v, s in zip(vec, sc):
            for vi, si in zip(v, s):
                assert _agree(float(vi[k]), si, 1e-13)
    lp = mass_rows(pos, fx, fy, MU_A, mg)
    assert np.allclose(lp1d_max(lp.plus), vec[0][0], equal_nan=True)


def test_row_layout_matches_model_3_4():
    """Explicit rows with the cap (model.md 3.4): order, coefficients and stationarity."""
    g, m = OBJECTS["gear1"]
    mg = m * G
    th = math.radians(80)
    assert math.degrees(math.atan2(g.L, g.w_wall)) == pytest.approx(76.6, abs=0.05)
    pos = fk(g, th, 0.005)
    assert pos.C_x < 0  # beyond atan(l/w) = 76.6 deg the CoM is on the wall side of B
    fx, fy = -0.4, 0.9
    lp = mass_rows(pos, fx, fy, MU_A, mg)
    b1, b2 = mass_b(pos, fx, fy, MU_A, mg)
    assert [(r.a, r.b, r.name) for r in lp.plus] == [
        (-pos.C_x, b1, "A"),
        (1.0, b2, "B"),
        (1.0, abs(mg), "cap"),
        (-1.0, 0.0, "nonneg"),
    ]
    assert [(r.a, r.b) for r in lp.minus] == [(pos.C_x, b1), (-1.0, b2), (1.0, abs(mg)), (-1.0, 0.0)]
    assert lp.A_plus == (-pos.C_x, 1.0, 1.0, -1.0) and lp.b_minus == (b1, b2, abs(mg), 0.0)
    w = (0.1, 0.2, 0.3, 0.4)
    assert stationarity(lp.plus, w) == pytest.approx(-1 - pos.C_x * 0.1 + 0.2 + 0.3 - 0.4)
    assert stationarity(lp.minus, w) == pytest.approx(-1 + pos.C_x * 0.1 - 0.2 + 0.3 - 0.4)
    assert len(mass_rows(pos, fx, fy, MU_A, mg, eps_max=math.inf).plus) == 3  # paper's 3 rows
    R_A, R_B = com_R(pos, fx, fy, MU_A, mg)
    c = com_rows(pos, fx, fy, MU_A, MU_B, mg)
    assert [(r.a, r.b) for r in c.plus] == [(1.0, R_A), (-1.0, -R_B), (-1.0, 0.0)]
    assert [(r.a, r.b) for r in c.minus] == [(-1.0, R_A), (1.0, -R_B), (-1.0, 0.0)]
    f = friction_rows(pos, fx, fy, MU_A, mg)
    assert [(r.a, r.b) for r in f.plus] == [(pos.A_x, -D(pos, MU_A)), (-fx, b2), (1.0, MU_A), (-1.0, 0.0)]
    assert [(r.a, r.b) for r in f.minus] == [(-pos.A_x, -D(pos, MU_A)), (fx, b2), (1.0, MU_A), (-1.0, 0.0)]


@pytest.mark.parametrize("m_P", [None, 0.0, 0.25, 0.6])
def test_a_force_on_the_planned_cone_keeps_the_finger_margin(m_P):
    """E1 and E6 of docs/execution.md: a finger force on the cone of the planned friction
    (1 - m_P) mu_P has the relative margin m_P against the real mu_P (0 without a margin)."""
    mu = planned_finger_mu(MU_P, m_P)
    f_nP = np.array([0.5, 2.0, 7.0])
    for sign in (1.0, -1.0):
        assert np.allclose(finger_margin(f_nP, sign * mu * f_nP, MU_P), m_P or 0.0, rtol=0, atol=1e-15)
    assert planned_finger_mu(MU_P, None) == MU_P  # no margin: the real friction, exactly
