"""The finger's coordinate on the far face in the spec's origins (model.md 6 #4).

Everything below the spec measures p_y from the far face's bottom edge (P = (L, y_F + p_y) in
F_B); a spec may write it from the face's top edge or its centre (`task.p_y_origin`). This is the
one conversion between the two, its inverse and the face's extent in each origin.
"""

from __future__ import annotations

#: origin -> (where it lies on the face, in units of its width w_F from the bottom edge; the
#: direction in which p_y grows there: +1 up the face, -1 down it)
P_Y_ORIGINS: dict[str, tuple[float, float]] = {"bottom": (0.0, 1.0), "top": (1.0, -1.0), "centre": (0.5, 1.0)}


def p_y_from_bottom(p_y: float, origin: str, w_F: float) -> float:
    """The finger position [m] from the far face's bottom edge of `p_y` [m] measured from `origin`
    on a face of width w_F [m]."""
    at, direction = P_Y_ORIGINS[origin]
    return at * w_F + direction * p_y


def p_y_in_origin(p_y: float, origin: str, w_F: float) -> float:
    """The inverse of `p_y_from_bottom`: a position [m] from the bottom edge, measured from `origin`."""
    at, direction = P_Y_ORIGINS[origin]
    return direction * (p_y - at * w_F)


def face_span(origin: str, w_F: float) -> tuple[float, float]:
    """The far face's extent (lowest, highest p_y) [m] measured from `origin`."""
    ends = p_y_in_origin(0.0, origin, w_F), p_y_in_origin(w_F, origin, w_F)
    return min(ends) + 0.0, max(ends) + 0.0  # + 0.0: the top origin's edge -(w_F - w_F) is -0.0
