"""One implementation, three number types: floats, numpy arrays and Pyomo expressions agree."""

from __future__ import annotations

import math
import pathlib
import subprocess
import sys

import numpy as np
import pyomo.environ as pe
import pytest
from mech_data import MU_A, MU_B, OBJECTS
from pyomo.core.expr.visitor import identify_variables

import pivotspec.mechanics as mech
from pivotspec.mechanics import (
    D,
    G,
    com_rows,
    equilibrium_residuals,
    equilibrium_residuals_explicit,
    finger_force,
    fk,
    friction_rows,
    mass_rows,
    stationarity,
    world_positions,
)


def _evaluate_all(g, theta, p_y, f_nA, f_nB, f_nP, f_tP, mg):
    """Every Pyomo-capable public formula, flattened into a list."""
    pos = fk(g, theta, p_y)
    fx, fy = finger_force(theta, f_nP, f_tP)
    out = list(pos) + [fx, fy, D(pos, MU_A)]
    out += list(equilibrium_residuals(g, theta, p_y, f_nA, f_nB, f_nP, f_tP, MU_A, MU_B, mg))
    out += list(
        equilibrium_residuals_explicit(g, theta, p_y, f_nA, MU_A * f_nA, f_nB, -MU_B * f_nB, f_nP, f_tP, MU_A, MU_B, mg)
    )
    w = world_positions(g, theta, p_y)
    out += [c for pt in w for c in pt]
    for lp in (
        mass_rows(pos, fx, fy, MU_A, mg),
        com_rows(pos, fx, fy, MU_A, MU_B, mg),
        friction_rows(pos, fx, fy, MU_A, mg),
    ):
        for rows in (lp.plus, lp.minus):
            out += [r.a for r in rows] + [r.b for r in rows]
            out.append(stationarity(rows, [0.5] * len(rows)))
    return out


@pytest.mark.parametrize("name", list(OBJECTS))
def test_float_numpy_pyomo_agree(name, rng):
    g, m = OBJECTS[name]
    mg = m * G
    K = 5
    th = rng.uniform(0, math.pi / 2, K)
    py = rng.uniform(0, g.w_F, K)
    f = rng.uniform(0, 1, (4, K))
    f[3] -= 0.5
    vec = _evaluate_all(g, th, py, *f, mg)

    mdl = pe.ConcreteModel()
    mdl.k = pe.RangeSet(0, K - 1)
    names = ["theta", "p_y", "f_nA", "f_nB", "f_nP", "f_tP"]
    for n in names:
        setattr(mdl, n, pe.Var(mdl.k))
    exprs = [_evaluate_all(g, *(getattr(mdl, n)[k] for n in names), mg) for k in range(K)]
    thetas = set()
    for k in range(K):
        vals = [th[k], py[k], *f[:, k]]
        for n, v in zip(names, vals):
            getattr(mdl, n)[k].fix(float(v))
        flo = _evaluate_all(g, *map(float, vals), mg)
        assert len(flo) == len(vec) == len(exprs[k])
        for j, (x, v, e) in enumerate(zip(flo, vec, exprs[k])):
            assert np.broadcast_to(v, (K,))[k] == pytest.approx(x, rel=1e-13, abs=1e-15), j
            assert pe.value(e) == pytest.approx(x, rel=1e-13, abs=1e-15), j
            if hasattr(e, "is_expression_type") and e.is_expression_type():
                thetas |= {id(v) for v in identify_variables(e, include_fixed=True)}
    # the expressions really depend on the decision variables (trig on Vars, not floats)
    assert id(mdl.theta[0]) in thetas
    psin = fk(g, mdl.theta[0], mdl.p_y[0]).A_x
    assert "sin" in str(psin)


def test_closed_forms_reject_pyomo():
    mdl = pe.ConcreteModel()
    mdl.t = pe.Var(initialize=0.2)
    g, m = OBJECTS["gear1"]
    pos = fk(g, mdl.t, 0.005)
    with pytest.raises(TypeError):
        mech.mass_margins(pos, -1.0, 0.5, MU_A, m * G)


def test_mechanics_is_a_leaf():
    """Imports nothing of pivotspec and does not load Pyomo until a Pyomo object is met."""
    src = pathlib.Path(mech.__file__).parent
    for f in src.glob("*.py"):
        text = f.read_text()
        assert "import pivotspec" not in text and "from pivotspec" not in text, f
        assert "from .." not in text, f
    code = (
        "import sys, pivotspec.mechanics as m; "
        "bad = [k for k in sys.modules if k.startswith('pivotspec.') and "
        "not k.startswith('pivotspec.mechanics')]; "
        "assert not bad, bad; assert 'pyomo' not in sys.modules; "
        "m.fk(m.box_geometry(0.084, 0.02), 0.3, 0.005)"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
