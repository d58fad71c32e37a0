"""Joint boxes on random instances, no solver (docs/joint-uncertainty.md): the box the closed form
certifies is tolerated everywhere (dense grid and random points, forces solved from eq. (1) by the
checker), and any larger box is not (the vertex counterpart is exact, not conservative)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from pivotspec import mechanics
from pivotspec.check.joint import box_sizes, contact_forces
from pivotspec.model import problem_from_spec, uncertainty_set
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]
KINDS = ("mass+com", "mass+friction")
N_INSTANCES = 60


def _instances(seed: int = 13):
    """Random parts, frictions, states and static equilibria (f_nB drawn inside its exact interval)."""
    rng = np.random.default_rng(seed)
    base = problem_from_spec(load_spec(ROOT / "specs/gear1-bilevel-mass.yaml"))
    out = []
    while len(out) < N_INSTANCES:
        l, w = rng.uniform(0.03, 0.13), rng.uniform(0.006, 0.03)
        mu_A, mu_B, mu_P = rng.uniform(0.05, 0.6), rng.uniform(0.05, 0.6), rng.uniform(0.5, 1.2)
        mg = -9.81 * rng.uniform(0.03, 0.3)
        geom = mechanics.box_geometry(l, w)
        theta, p_y = rng.uniform(0.0, math.pi / 2), rng.uniform(0.0, w)
        interval = mechanics.static_force_interval(geom, theta, p_y, mu_A, mu_B, mu_P, mg)
        if interval is None:
            continue
        f_nB = rng.uniform(*interval)
        _f_nA, f_nP, f_tP = mechanics.static_forces_at(geom, theta, p_y, f_nB, mu_A, mu_B, mg)
        prob = dataclasses.replace(
            base,
            geom=geom,
            mu_A=mu_A,
            mu_B=mu_B,
            mu_P=mu_P,
            mg=mg,
            caps={"mass": abs(mg), "com": None, "friction": mu_A},
            ratios={
                "mass+com": abs(mg) / geom.c_x * rng.uniform(0.2, 5.0),
                "mass+friction": abs(mg) / mu_A * rng.uniform(0.2, 5.0),
            },
        )
        f_x, f_y = mechanics.finger_force(theta, f_nP, f_tP)
        out.append((prob, mechanics.fk(geom, theta, p_y), f_x, f_y))
    return out


INSTANCES = _instances()


def _worst_force(prob, kind, pos, f_x, f_y, s, e, z) -> float:
    """The least normal force (or lever) at the points (e, z) in [-1, 1]^2 of the box of size s."""
    k = uncertainty_set(kind).ratio(prob)
    forces = contact_forces(prob, kind, pos, f_x, f_y, k * s * e, s * z)
    return float(np.min(np.stack(np.broadcast_arrays(*forces.values()))))


@pytest.mark.parametrize("kind", KINDS)
def test_the_certified_box_holds_everywhere_and_no_larger_box_does(kind):
    u = uncertainty_set(kind)
    grid = np.linspace(-1.0, 1.0, 41)
    e, z = np.meshgrid(grid, grid, indexing="ij")
    rng = np.random.default_rng(7)
    exact = 0
    for prob, pos, f_x, f_y in INSTANCES:
        _, s = u.closed_forms(prob, pos, f_x, f_y)
        s = float(s)
        assert np.isfinite(s) and s >= 0
        scale = abs(prob.mg)  # forces are O(|mg|); the lever (friction box) is O(w) and never near 0 here
        inside = _worst_force(prob, kind, pos, f_x, f_y, s, e, z)
        random = _worst_force(prob, kind, pos, f_x, f_y, s, rng.uniform(-1, 1, 2000), rng.uniform(-1, 1, 2000))
        assert min(inside, random) >= -1e-12 * scale, (kind, s, inside, random)
        capped = bool(u.capped(prob, pos, f_x, f_y)[0][0])
        if not capped:  # a contact sets s*: the box 1e-6 larger loses it at some grid point
            exact += 1
            assert _worst_force(prob, kind, pos, f_x, f_y, s * (1 + 1e-6) + 1e-15, e, z) < 0, (kind, s)
    assert exact >= N_INSTANCES // 3  # the exactness claim was tested, not skipped by caps


@pytest.mark.parametrize("kind", KINDS)
def test_closed_form_box_equals_bisection_on_solved_forces(kind):
    u = uncertainty_set(kind)
    for prob, pos, f_x, f_y in INSTANCES[:20]:  # a bisection per instance: 20 keep the test short
        _, s = u.closed_forms(prob, pos, f_x, f_y)
        own = box_sizes(
            prob, kind, mechanics.Positions(*(np.atleast_1d(v) for v in pos)), np.atleast_1d(f_x), np.atleast_1d(f_y)
        )
        assert float(own[0]) == pytest.approx(float(s), rel=1e-9, abs=1e-15)


def test_the_box_lies_inside_the_one_dimensional_margins():
    """On its axes the joint conditions contain the 1-D ones: the half-widths never exceed them."""
    for prob, pos, f_x, f_y in INSTANCES:
        eps_p, eps_m = uncertainty_set("mass").closed_forms(prob, pos, f_x, f_y)
        r_p, r_m = uncertainty_set("com").closed_forms(prob, pos, f_x, f_y)
        d_p, d_m = uncertainty_set("friction").closed_forms(prob, pos, f_x, f_y)
        e_mc, r = uncertainty_set("mass+com").closed_forms(prob, pos, f_x, f_y)
        e_mf, d = uncertainty_set("mass+friction").closed_forms(prob, pos, f_x, f_y)
        assert e_mc <= min(eps_p, eps_m) + 1e-12 and r <= min(r_p, r_m) + 1e-15
        assert e_mf <= min(eps_p, eps_m) + 1e-12 and d <= min(d_p, d_m) + 1e-12


def test_a_bilinear_condition_is_least_at_a_vertex():
    """The proof's step, on the kind's own conditions: the minimum over a dense grid of the box is
    the minimum over its four vertices."""
    u = uncertainty_set("mass+com")
    grid = np.linspace(-1.0, 1.0, 61)
    e, z = np.meshgrid(grid, grid, indexing="ij")
    for prob, pos, f_x, f_y in INSTANCES[:20]:
        s = 0.3 * prob.geom.w_wall
        k = u.ratio(prob)
        for cond in u.conditions(prob):
            values = np.asarray(cond.fn(prob, pos, f_x, f_y, k * s * e, s * z), dtype=float)
            corners = values[[0, 0, -1, -1], [0, -1, 0, -1]] if values.ndim == 2 else values
            assert values.min() >= np.min(corners) - 1e-12 * max(1.0, abs(values).max())
