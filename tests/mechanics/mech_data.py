"""Shared data (not fixtures) for the mechanics tests: Table I objects (model.md 5.1) and random states."""

from __future__ import annotations

import math

from pivotspec.mechanics import G, Geometry, box_geometry, peg_geometry

MM = 1e-3
MU_A = MU_B = 0.3
MU_P = 0.8

# name -> (geometry, mass kg); pegs per model.md 5.1: wider rectangle at the wall, coaxial
OBJECTS = {
    "gear1": (box_geometry(84 * MM, 20 * MM), 0.140),
    "gear2": (box_geometry(121 * MM, 9.5 * MM), 0.100),
    "peg1": (peg_geometry([(40 * MM, 28 * MM), (36 * MM, 20 * MM)]), 0.045),
    "peg2": (peg_geometry([(40 * MM, 11 * MM), (28 * MM, 10 * MM)]), 0.085),
}


def random_geometry(rng) -> Geometry:
    """A random valid box or two-rectangle peg (sizes 5-150 mm)."""
    if rng.random() < 0.5:
        return box_geometry(rng.uniform(20, 150) * MM, rng.uniform(5, 40) * MM)
    w1 = rng.uniform(8, 40)
    w2 = rng.uniform(3, w1)
    align = rng.choice(["coaxial", "bottom", "top"])
    return peg_geometry(
        [(rng.uniform(10, 80) * MM, w1 * MM), (rng.uniform(10, 80) * MM, w2 * MM)],
        align=str(align),
        com_weighting=str(rng.choice(["area", "volume"])),
    )


def random_case(rng):
    """Random geometry, state, friction and weight: (geom, theta, p_y, mu_A, mu_B, mg)."""
    geom = random_geometry(rng)
    theta = rng.uniform(0, math.pi / 2)
    p_y = rng.uniform(0, geom.w_F)
    mu_A = rng.uniform(0.0, 0.9)
    mu_B = rng.uniform(0.0, 0.9)
    mg = rng.uniform(0.05, 0.3) * G
    return geom, theta, p_y, mu_A, mu_B, mg
