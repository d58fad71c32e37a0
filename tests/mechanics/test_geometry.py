"""Geometry, peg centroids and validity, forward kinematics (model.md 1.3, 1.4, 5.1)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from mech_data import MM, OBJECTS, random_geometry

from pivotspec.mechanics import (
    P_Y_ORIGINS,
    Geometry,
    body_to_world,
    box_geometry,
    face_span,
    finger_height,
    fk,
    p_y_from_bottom,
    p_y_in_origin,
    peg_geometry,
    peg_is_valid,
    peg_offsets,
    world_positions,
)

PEG1 = [(40 * MM, 28 * MM), (36 * MM, 20 * MM)]
PEG2 = [(40 * MM, 11 * MM), (28 * MM, 10 * MM)]


def test_box_geometry_matches_model_1_3():
    g = box_geometry(84 * MM, 20 * MM)
    assert (g.w_wall, g.L, g.y_F, g.w_F) == (20 * MM, 84 * MM, 0.0, 20 * MM)
    assert (g.c_x, g.c_y) == pytest.approx((42 * MM, 10 * MM), abs=1e-15)
    assert g.length == g.L
    assert finger_height(g, 5 * MM) == g.finger_height(5 * MM) == pytest.approx(5 * MM)


@pytest.mark.parametrize(
    "rects, cx_area, cy, cx_vol",
    [
        (PEG1, 34.87, 14.00, 31.96),
        (PEG2, 33.22, 5.50, 32.46),
    ],
)
def test_peg_centroids_match_model_1_4(rects, cx_area, cy, cx_vol):
    ga = peg_geometry(rects, "coaxial", "area")
    gv = peg_geometry(rects, "coaxial", "volume")
    assert ga.c_x / MM == pytest.approx(cx_area, abs=0.005)
    assert ga.c_y / MM == pytest.approx(cy, abs=0.005)
    assert gv.c_x / MM == pytest.approx(cx_vol, abs=0.005)
    assert gv.c_y / MM == pytest.approx(cy, abs=0.005)  # coaxial: on the axis either way


def test_peg_layout_model_5_1():
    g1 = peg_geometry(PEG1)
    assert (g1.w_wall, g1.L, g1.y_F, g1.w_F) == pytest.approx((28 * MM, 76 * MM, 4 * MM, 20 * MM))
    # finger p_y,0 = w1/4 from its bottom edge: 9 mm (peg 1) and 3 mm (peg 2) above B
    assert g1.finger_height(g1.w_F / 4) / MM == pytest.approx(9.0)
    g2 = peg_geometry(PEG2)
    assert g2.finger_height(g2.w_F / 4) / MM == pytest.approx(3.0)
    assert peg_offsets(PEG1, "coaxial") == pytest.approx([0, 4 * MM])
    assert peg_offsets(PEG1, "bottom") == pytest.approx([0, 0])
    assert peg_offsets(PEG1, "top") == pytest.approx([0, 8 * MM])


@pytest.mark.parametrize("align", ["coaxial", "bottom", "top"])
def test_peg_validity_rejects_narrow_part_at_wall(align):
    for rects in (PEG1, PEG2):
        assert peg_is_valid(rects, align)
        narrow_first = rects[::-1]
        assert not peg_is_valid(narrow_first, align)
        with pytest.raises(ValueError, match="widest"):
            peg_geometry(narrow_first, align)
    with pytest.raises(ValueError):
        peg_offsets(PEG1, "middle")


def _corners(geom):
    pts = []
    for X, y, l, w in geom.rects:
        pts += [(X, y), (X + l, y), (X, y + w), (X + l, y + w)]
    return np.array(pts)


def test_validity_argument_of_1_3_holds_for_valid_and_fails_for_invalid(rng):
    """Valid shapes: every corner stays above the floor and off the wall on [0, pi/2]; B on the
    floor, A on the wall.  The narrow-at-wall pegs of 1.4 penetrate floor or wall (why they are rejected)."""
    thetas = np.linspace(0, math.pi / 2, 91)
    for _ in range(30):
        g = random_geometry(rng)
        pts = _corners(g)
        for th in thetas:
            x, y = body_to_world(g, th, pts[:, 0], pts[:, 1])
            assert np.all(y >= -1e-15) and np.all(x >= -1e-15)
            w = world_positions(g, th, 0.0)
            assert abs(w.B[1]) < 1e-15 and abs(w.A[0]) < 1e-15
    # invalid shapes, built by hand (peg_geometry would refuse them)
    for align, y2 in (("coaxial", -4 * MM), ("bottom", 0.0)):
        bad = Geometry(
            w_wall=20 * MM,
            L=76 * MM,
            y_F=0.0,
            w_F=20 * MM,
            c_x=0.03,
            c_y=0.01,
            rects=((0.0, 0.0, 36 * MM, 20 * MM), (36 * MM, y2, 40 * MM, 28 * MM)),
        )
        pts = _corners(bad)
        worst_y = min(body_to_world(bad, th, pts[:, 0], pts[:, 1])[1].min() for th in thetas)
        worst_x = min(body_to_world(bad, th, pts[:, 0], pts[:, 1])[0].min() for th in thetas)
        if align == "coaxial":
            assert worst_y < -1e-3  # lifts B off the floor near theta = 0
        else:
            assert worst_x < -1e-3  # drives the wide part into the wall near theta = pi/2


def test_fk_closed_form_and_rigidity(rng):
    g, _ = OBJECTS["gear1"]
    p0 = fk(g, 0.0, 5 * MM)
    assert p0 == pytest.approx((0.0, 20 * MM, 42 * MM, 10 * MM, 84 * MM, 5 * MM, 0.0), abs=1e-15)
    p1 = fk(g, math.pi / 2, 5 * MM)
    assert p1 == pytest.approx((-20 * MM, 0.0, -10 * MM, 42 * MM, -5 * MM, 84 * MM, 20 * MM), abs=1e-15)
    # rigid motion: distances between A, C, P equal their body-frame distances at every angle
    for _ in range(50):
        g = random_geometry(rng)
        th, py = rng.uniform(0, math.pi / 2), rng.uniform(0, g.w_F)
        p = fk(g, th, py)
        body = {"A": (0, g.w_wall), "C": (g.c_x, g.c_y), "P": (g.L, g.y_F + py), "B": (0, 0)}
        rel = {"A": (p.A_x, p.A_y), "C": (p.C_x, p.C_y), "P": (p.P_x, p.P_y), "B": (0, 0)}
        for a, body_a in body.items():
            for b, body_b in body.items():
                assert math.dist(rel[a], rel[b]) == pytest.approx(math.dist(body_a, body_b), abs=1e-14)
        # the angle of AB measured in the world equals theta + pi/2 (CCW body rotation)
        assert math.atan2(p.A_y, p.A_x) == pytest.approx(th + math.pi / 2, abs=1e-12)


def test_fk_vectorised_over_knots(rng):
    g, _ = OBJECTS["peg1"]
    th = np.linspace(0, math.pi / 2, 16)
    py = np.linspace(0, g.w_F, 16)
    P = fk(g, th, py)
    for k in range(16):
        pk = fk(g, float(th[k]), float(py[k]))
        assert np.array([c[k] for c in P]) == pytest.approx(np.array(pk), abs=1e-15)


def test_geometry_rejects_face_outside_wall_width():
    with pytest.raises(ValueError):
        Geometry(w_wall=0.01, L=0.05, y_F=0.002, w_F=0.009, c_x=0.02, c_y=0.005)
    with pytest.raises(ValueError):
        Geometry(w_wall=0.01, L=-0.05, y_F=0.0, w_F=0.01, c_x=0.02, c_y=0.005)


@pytest.mark.parametrize("origin", list(P_Y_ORIGINS))
def test_p_y_origins_convert_both_ways_and_span_the_face(origin):
    """model.md 6 #4: a spec's p_y from the face's bottom edge, top edge (measured down) or centre."""
    w_F = 0.009
    bottom_edge, top_edge = {"bottom": (0.0, w_F), "top": (w_F, 0.0), "centre": (-w_F / 2, w_F / 2)}[origin]
    assert p_y_from_bottom(bottom_edge, origin, w_F) == pytest.approx(0.0, abs=1e-18)
    assert p_y_from_bottom(top_edge, origin, w_F) == pytest.approx(w_F, abs=1e-18)
    assert face_span(origin, w_F) == (min(bottom_edge, top_edge), max(bottom_edge, top_edge))
    for p in np.linspace(0.0, w_F, 7):
        assert p_y_from_bottom(p_y_in_origin(p, origin, w_F), origin, w_F) == pytest.approx(p, abs=1e-18)
    assert p_y_from_bottom(0.00225, "bottom", w_F) == 0.00225  # the shipped specs' origin: exactly the spec's value
