"""A box: one l x w rectangle in the side view (the gears, model.md 1.3)."""

from __future__ import annotations

from typing import ClassVar, Literal

from pydantic import Field

from pivotspec import mechanics

from ._base import Depth, PositiveLength, Shape, register


@register
class Box(Shape):
    """A single l x w rectangle in the side view (a gear: l = diameter, w = thickness; model.md 1.3)."""

    size_field: ClassVar[str] = "length"

    shape: Literal["box"] = Field(description="side-view shape")
    length: PositiveLength = Field(description="l: long side, from the wall face to the finger face [m]")
    width: PositiveLength = Field(description="w: the end faces' width; A is w above B [m]")
    depth: Depth = 0.02

    def geometry(self) -> mechanics.Geometry:
        return mechanics.box_geometry(self.length, self.width)

    def dimensions(self) -> str:
        return f"{self.length * 1e3:g} x {self.width * 1e3:g} mm"
