"""The geometry's primitive (`Rect`) and the constructor shapes share (`rects_geometry`): the
shipped shapes' numbers, read from their spec files, are those of the code before the registry
(issue 28), to the last bit."""

from __future__ import annotations

from pathlib import Path

import pytest

from pivotspec.mechanics import Geometry, Rect, box_geometry, rects_geometry
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]
MM = 1e-3

#: (w_wall, L, y_F, w_F, c_x, c_y) as float.hex, computed at commit 353cd9c (before the registry)
BEFORE = {
    "gear1": (
        "0x1.47ae147ae147bp-6",
        "0x1.5810624dd2f1bp-4",
        "0x0.0p+0",
        "0x1.47ae147ae147bp-6",
        "0x1.5810624dd2f1bp-5",
        "0x1.47ae147ae147bp-7",
    ),
    "gear2": (
        "0x1.374bc6a7ef9dbp-7",
        "0x1.ef9db22d0e560p-4",
        "0x0.0p+0",
        "0x1.374bc6a7ef9dbp-7",
        "0x1.ef9db22d0e560p-5",
        "0x1.374bc6a7ef9dbp-8",
    ),
    "peg1": (
        "0x1.cac083126e979p-6",
        "0x1.374bc6a7ef9dcp-4",
        "0x1.0624dd2f1a9fcp-8",
        "0x1.47ae147ae147bp-6",
        "0x1.1da6c747807d7p-5",
        "0x1.cac083126e97ap-7",
    ),
    "peg2": (
        "0x1.6872b020c49bap-7",
        "0x1.16872b020c49cp-4",
        "0x1.0624dd2f1a9f8p-11",
        "0x1.47ae147ae147bp-7",
        "0x1.10280cbe3c87bp-5",
        "0x1.6872b020c49bap-8",
    ),
}


@pytest.mark.parametrize("name", sorted(BEFORE))
def test_the_shipped_shapes_geometry_is_unchanged_to_the_bit(name):
    g = load_spec(ROOT / f"specs/{name}-benchmark.yaml").object.geometry()
    assert tuple(float(v).hex() for v in (g.w_wall, g.L, g.y_F, g.w_F, g.c_x, g.c_y)) == BEFORE[name]
    assert all(isinstance(r, Rect) for r in g.rects) and len(g.rects) == (1 if name.startswith("gear") else 2)


def test_a_rect_knows_its_area_centre_and_outline():
    r = Rect(x=40 * MM, y=4 * MM, length=36 * MM, width=20 * MM)
    assert r.area == pytest.approx(720e-6) and r.centre == pytest.approx((58 * MM, 14 * MM))
    xs, ys = r.corners()
    assert xs == pytest.approx((0.040, 0.076, 0.076, 0.040)) and ys == pytest.approx((0.004, 0.004, 0.024, 0.024))


def test_rects_geometry_places_A_the_finger_face_and_the_centroid():
    """An L of two rectangles (a tall one on the wall, a long low one): A is the top of the wall
    rectangle, the finger face the far end of `far`, the CoM the area-weighted centroid."""
    wall, foot = Rect(0.0, 0.0, 10 * MM, 30 * MM), Rect(10 * MM, 0.0, 50 * MM, 10 * MM)
    g = rects_geometry([wall, foot])
    assert (g.w_wall, g.L, g.y_F, g.w_F) == pytest.approx((30 * MM, 60 * MM, 0.0, 10 * MM))
    assert (g.c_x, g.c_y) == pytest.approx(((300 * 5 + 500 * 35) / 800 * MM, (300 * 15 + 500 * 5) / 800 * MM))
    assert g.extent == pytest.approx((0.0, 0.060, 0.0, 0.030))
    # one rectangle: the box's closed form, up to the rounding of its area weight
    l, w = 84 * MM, 20 * MM
    one, box = rects_geometry([Rect(0.0, 0.0, l, w)]), box_geometry(l, w)
    assert (one.c_x, one.c_y) == pytest.approx((box.c_x, box.c_y), rel=1e-15) and one.rects == box.rects


def test_rects_geometry_refuses_a_part_off_the_wall_or_a_face_above_it():
    with pytest.raises(ValueError, match="no rectangle on the wall face"):
        rects_geometry([Rect(1 * MM, 0.0, 10 * MM, 10 * MM)])
    with pytest.raises(ValueError, match="must be the part's far end"):
        rects_geometry([Rect(0.0, 0.0, 10 * MM, 10 * MM), Rect(0.0, 10 * MM, 20 * MM, 5 * MM)], far=0)
    with pytest.raises(ValueError, match="far face must lie within the wall-end width"):
        rects_geometry([Rect(0.0, 0.0, 10 * MM, 10 * MM), Rect(10 * MM, 0.0, 10 * MM, 20 * MM)])
    assert isinstance(rects_geometry([Rect(0.0, 0.0, 10 * MM, 10 * MM)]), Geometry)
