"""Part geometry in the body frame F_B (model.md 1.3, 1.4).

Body frame: origin at B (lower corner of the near face, the face against the wall), x_B along the
long side pointing away from the wall at theta = 0, y_B across the thickness (up at theta = 0).
All lengths are in metres (SI).  A = (0, w_wall), B = (0, 0), the finger face is at x_B = L and
spans y_B in [y_F, y_F + w_F]; the finger touches it at P = (L, y_F + p_y).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

__all__ = [
    "ALIGNMENTS",
    "COM_WEIGHTINGS",
    "Geometry",
    "box_geometry",
    "finger_height",
    "peg_geometry",
    "peg_is_valid",
    "peg_offsets",
]

ALIGNMENTS = ("coaxial", "bottom", "top")
COM_WEIGHTINGS = ("area", "volume")
_TOL = 1e-12


@dataclass(frozen=True)
class Geometry:
    """Planar geometry of the part in the body frame F_B (model.md 1.3/1.4), SI units (m).

    Attributes
    ----------
    w_wall : height of A above B in the body frame (m) = width of the wall-end rectangle.
    L      : body x of the far (finger) face (m) = total length, sum of l_i.
    y_F    : body y of the bottom edge of the far face (m).
    w_F    : width of the far face (m); the finger coordinate p_y lies in [0, w_F].
    c_x, c_y : centre of mass in the body frame, measured from B (m).
    depth  : out-of-plane thickness (m), only for drawing / simulation; None if unknown.
    rects  : the rectangles (X_i, y_i, l_i, w_i) in body coordinates, wall end first (drawing).
    """

    w_wall: float
    L: float
    y_F: float
    w_F: float
    c_x: float
    c_y: float
    depth: float | None = None
    rects: tuple[tuple[float, float, float, float], ...] = ()

    def __post_init__(self) -> None:
        if not (self.w_wall > 0 and self.L > 0 and self.w_F > 0):
            raise ValueError(f"Geometry needs w_wall, L, w_F > 0, got {self.w_wall}, {self.L}, {self.w_F}")
        if self.y_F < -_TOL or self.y_F + self.w_F > self.w_wall * (1 + _TOL) + _TOL:
            raise ValueError(
                "far face must lie within the wall-end width (model.md 1.4 validity): "
                f"need 0 <= y_F and y_F + w_F <= w_wall, got y_F={self.y_F}, w_F={self.w_F}, "
                f"w_wall={self.w_wall}")
        if self.depth is not None and not self.depth > 0:
            raise ValueError(f"depth must be > 0 or None, got {self.depth}")

    @property
    def length(self) -> float:
        """Total length of the part along x_B (m); same as L."""
        return self.L

    def finger_height(self, p_y: Any) -> Any:
        """Body-y of the finger contact P (m): y_F + p_y (model.md 1.4)."""
        return self.y_F + p_y


def finger_height(geom: Geometry, p_y: Any) -> Any:
    """Body-y of the finger contact P (m): y_F + p_y (model.md 1.4)."""
    return geom.y_F + p_y


def box_geometry(length: float, width: float, depth: float | None = None) -> Geometry:
    """Single rectangle l x w (model.md 1.3): A = (0, w), C = (l/2, w/2), finger face = whole end.

    ``length`` l and ``width`` w in m (for the gears: l = diameter, w = thickness).
    """
    l, w = float(length), float(width)
    return Geometry(w_wall=w, L=l, y_F=0.0, w_F=w, c_x=l / 2, c_y=w / 2, depth=depth,
                    rects=((0.0, 0.0, l, w),))


def _check_rects(rects: Sequence[tuple[float, float]]) -> list[tuple[float, float]]:
    out = [(float(l), float(w)) for l, w in rects]
    if not out:
        raise ValueError("a peg needs at least one rectangle")
    for i, (l, w) in enumerate(out):
        if not (l > 0 and w > 0):
            raise ValueError(f"rectangle {i} (wall end = 0) needs positive length and width, got {(l, w)}")
    return out


def peg_offsets(rects: Iterable[tuple[float, float]], align: str = "coaxial") -> list[float]:
    """Body-y offsets y_i (m) of each rectangle's bottom edge (model.md 1.4).

    ``rects`` are (length, width) pairs listed from the wall end.  w_wall is the width of the first
    (wall-end) rectangle.  align "coaxial": y_i = (w_wall - w_i)/2; "bottom": 0; "top": w_wall - w_i.
    """
    rs = _check_rects(list(rects))
    w_wall = rs[0][1]
    if align == "coaxial":
        return [(w_wall - w) / 2 for _, w in rs]
    if align == "bottom":
        return [0.0 for _ in rs]
    if align == "top":
        return [w_wall - w for _, w in rs]
    raise ValueError(f"align must be one of {ALIGNMENTS}, got {align!r}")


def peg_is_valid(rects: Iterable[tuple[float, float]], align: str = "coaxial") -> bool:
    """True iff every rectangle lies within the wall-end width: 0 <= y_i, y_i + w_i <= w_wall.

    This is the condition of model.md 1.4 under which B stays the lowest point and A the point
    nearest the wall on [0, pi/2]; with the alignments offered it means the wall-end rectangle is
    the widest.
    """
    rs = _check_rects(list(rects))
    w_wall = rs[0][1]
    ys = peg_offsets(rs, align)
    tol = _TOL * w_wall
    return all(y >= -tol and y + w <= w_wall + tol for y, (_, w) in zip(ys, rs))


def peg_geometry(rects: Iterable[tuple[float, float]], align: str = "coaxial",
                 com_weighting: str = "area", depth: float | None = None) -> Geometry:
    """Geometry of a stack of rectangles along x_B (model.md 1.4), SI units (m).

    ``rects``: (length, width) pairs from the wall end to the far (finger) end.  The finger face is
    the far face of the last rectangle.  CoM: "area" weights each rectangle by l_i w_i (uniform
    planar density, default); "volume" by l_i w_i^2 (coaxial cylinders).  Raises ValueError for a
    shape that violates the validity condition of model.md 1.4 (narrow part at the wall).
    """
    rs = _check_rects(list(rects))
    if com_weighting not in COM_WEIGHTINGS:
        raise ValueError(f"com_weighting must be one of {COM_WEIGHTINGS}, got {com_weighting!r}")
    ys = peg_offsets(rs, align)
    if not peg_is_valid(rs, align):
        raise ValueError(
            f"invalid peg {rs} with align={align!r}: every rectangle must satisfy 0 <= y_i and "
            "y_i + w_i <= w_wall (the wall-end rectangle must be the widest, model.md 1.4)")
    w_wall = rs[0][1]
    X = 0.0
    boxes = []
    sw = sx = sy = 0.0
    for (l, w), y in zip(rs, ys):
        weight = l * w if com_weighting == "area" else l * w * w
        sw += weight
        sx += weight * (X + l / 2)
        sy += weight * (y + w / 2)
        boxes.append((X, y, l, w))
        X += l
    return Geometry(w_wall=w_wall, L=X, y_F=ys[-1], w_F=rs[-1][1], c_x=sx / sw, c_y=sy / sw,
                    depth=depth, rects=tuple(boxes))
