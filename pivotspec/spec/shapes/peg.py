"""A peg: two or more rectangles from the wall end to the finger end (model.md 1.4)."""

from __future__ import annotations

from typing import ClassVar, Literal

from pydantic import Field

from pivotspec import mechanics

from .._model import _Model
from ._base import Depth, PositiveLength, Shape, ShapeIssue, register


class Rectangle(_Model):
    """One rectangle of a two-rectangle peg, in the side view."""

    length: PositiveLength = Field(description="extent along the part's long axis x_B [m]")
    width: PositiveLength = Field(description="extent across the part, along y_B [m]")


@register
class Peg(Shape):
    """Two (or more) rectangles from the wall end to the far end (model.md 1.4)."""

    size_field: ClassVar[str] = "rectangles"

    shape: Literal["peg"] = Field(description="side-view shape")
    rectangles: list[Rectangle] = Field(
        min_length=2, max_length=8, description="rectangles listed from the wall end to the far (finger) end"
    )
    align: Literal["coaxial", "bottom", "top"] = Field(
        "coaxial", description="how narrower rectangles sit on the wall-end one"
    )
    com_weighting: Literal["area", "volume"] = Field(
        "area", description="CoM from area (planar density) or l*w^2 (coaxial cylinders) weights"
    )
    depth: Depth = 0.02

    def _sizes(self) -> list[tuple[float, float]]:
        """(length, width) of each rectangle, wall end first [m]."""
        return [(r.length, r.width) for r in self.rectangles]

    def geometry(self) -> mechanics.Geometry:
        return mechanics.peg_geometry(self._sizes(), self.align, self.com_weighting)

    def dimensions(self) -> str:
        return " + ".join(f"{r.length * 1e3:g}x{r.width * 1e3:g}" for r in self.rectangles) + " mm"

    def issues(self) -> list[ShapeIssue]:
        if mechanics.peg_is_valid(self._sizes(), self.align):
            return []
        widths = ", ".join(f"{r.width * 1e3:g} mm" for r in self.rectangles)
        why = "the wall-end (first) rectangle must be the widest so that A and B are the extreme corners (model.md 1.4)"
        return [(("rectangles",), why, widths)]
