"""Part geometry in the body frame F_B (model.md 1.3, 1.4).

Body frame: origin at B (lower corner of the near face, the face against the wall), x_B along the
long side pointing away from the wall at theta = 0, y_B across the thickness (up at theta = 0).
All lengths are in metres (SI).  A = (0, w_wall), B = (0, 0), the finger face is at x_B = L and
spans y_B in [y_F, y_F + w_F]; the finger touches it at P = (L, y_F + p_y).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

__all__ = [
    "ALIGNMENTS",
    "COM_WEIGHTINGS",
    "Geometry",
    "Rect",
    "box_geometry",
    "finger_height",
    "peg_geometry",
    "peg_is_valid",
    "peg_offsets",
    "rects_geometry",
]

ALIGNMENTS = ("coaxial", "bottom", "top")
COM_WEIGHTINGS = ("area", "volume")
_TOL = 1e-12


class Rect(NamedTuple):
    """One rectangle of the part in the body frame F_B (m): the primitive every shape's side view is
    built from, and what the scene (collision boxes), the filmstrip and the MCAP recording draw."""

    x: float  # body x of its near (wall-side) edge [m]
    y: float  # body y of its bottom edge [m]
    length: float  # extent along x_B [m]
    width: float  # extent along y_B [m]

    @property
    def area(self) -> float:
        """l w [m^2]: the rectangle's weight in an area-weighted centre of mass."""
        return self.length * self.width

    @property
    def centre(self) -> tuple[float, float]:
        """Its centroid (x + l/2, y + w/2) in the body frame [m]."""
        return self.x + self.length / 2, self.y + self.width / 2

    def corners(self) -> tuple[tuple[float, float, float, float], tuple[float, float, float, float]]:
        """Body x and y of its corners [m], counter-clockwise from the lower near one (a closed outline)."""
        x1, y1 = self.x + self.length, self.y + self.width
        return (self.x, x1, x1, self.x), (self.y, self.y, y1, y1)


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
    rects  : the part's side view as rectangles (`Rect`) in body coordinates, wall end first: what
             the replay's collision shape, its inertia and the drawings are made of.
    """

    w_wall: float
    L: float
    y_F: float
    w_F: float
    c_x: float
    c_y: float
    depth: float | None = None
    rects: tuple[Rect, ...] = ()

    def __post_init__(self) -> None:
        if not (self.w_wall > 0 and self.L > 0 and self.w_F > 0):
            raise ValueError(f"Geometry needs w_wall, L, w_F > 0, got {self.w_wall}, {self.L}, {self.w_F}")
        if self.y_F < -_TOL or self.y_F + self.w_F > self.w_wall * (1 + _TOL) + _TOL:
            raise ValueError(
                "far face must lie within the wall-end width (model.md 1.4 validity): "
                f"need 0 <= y_F and y_F + w_F <= w_wall, got y_F={self.y_F}, w_F={self.w_F}, "
                f"w_wall={self.w_wall}"
            )
        if self.depth is not None and not self.depth > 0:
            raise ValueError(f"depth must be > 0 or None, got {self.depth}")

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) of the box that holds the rectangles, body frame [m]."""
        return (
            min(r.x for r in self.rects),
            max(r.x + r.length for r in self.rects),
            min(r.y for r in self.rects),
            max(r.y + r.width for r in self.rects),
        )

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
    return Geometry(w_wall=w, L=l, y_F=0.0, w_F=w, c_x=l / 2, c_y=w / 2, depth=depth, rects=(Rect(0.0, 0.0, l, w),))


def rects_geometry(
    rects: Sequence[Rect], far: int = -1, weights: Sequence[float] | None = None, depth: float | None = None
) -> Geometry:
    """The geometry of a part made of `rects` (body frame, m; the shapes' common constructor).

    A = (0, w_wall) is the top of the rectangles on the wall face x_B = 0; the finger face is the
    far edge of `rects[far]` (at L, the largest x_B); the CoM weights each rectangle's centroid by
    `weights` (default: its area l w, a uniform planar density). Raises ValueError, as `Geometry`
    does, when the finger face does not lie within the wall-end width (model.md 1.4).
    """
    on_wall = [r.y + r.width for r in rects if r.x == 0]
    if not on_wall:
        raise ValueError(f"no rectangle on the wall face x_B = 0, where A and B lie (model.md 1.3): {list(rects)}")
    weights = [r.area for r in rects] if weights is None else weights
    sw = sx = sy = 0.0
    for r, weight in zip(rects, weights):
        cx, cy = r.centre
        sw += weight
        sx += weight * cx
        sy += weight * cy
    face, L = rects[far], max(r.x + r.length for r in rects)
    if face.x + face.length != L:
        raise ValueError(
            f"the finger face, the far end of rectangle {far}, must be the part's far end x_B = L = {L:g} m, "
            f"got {face.x + face.length:g} m"
        )
    return Geometry(
        w_wall=max(on_wall), L=L, y_F=face.y, w_F=face.width, c_x=sx / sw, c_y=sy / sw, depth=depth, rects=tuple(rects)
    )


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


def peg_geometry(
    rects: Iterable[tuple[float, float]],
    align: str = "coaxial",
    com_weighting: str = "area",
    depth: float | None = None,
) -> Geometry:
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
            "y_i + w_i <= w_wall (the wall-end rectangle must be the widest, model.md 1.4)"
        )
    X = 0.0
    boxes = []
    for (l, w), y in zip(rs, ys):
        boxes.append(Rect(X, y, l, w))
        X += l
    weights = [r.area if com_weighting == "area" else r.area * r.width for r in boxes]
    return rects_geometry(boxes, weights=weights, depth=depth)
