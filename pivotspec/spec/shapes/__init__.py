"""The registry of shapes: the parts a spec's `object:` may be.

A shape is one small module with a `@register`ed subclass of `Shape`: its pydantic spec model (the
spec's `object` is the union of the registered models, discriminated on `shape`), its physical
checks (`issues`) and its `geometry()`, built from `mechanics.Rect`s, which the mechanics, the
replay's scene and the report's filmstrip read. A new shape is one new module
(docs/architecture.md, "Adding a shape").
"""

from __future__ import annotations

from ._base import (
    Depth,
    Mass,
    PositiveLength,
    Shape,
    ShapeIssue,
    on_change,
    register,
    shape_models,
    shape_names,
    shape_union,
    unregister,
)

# importing a shape's module registers it; this order is the order of the schema and the messages
from . import box  # noqa: F401  isort: skip
from . import peg  # noqa: F401  isort: skip

__all__ = [
    "Depth",
    "Mass",
    "PositiveLength",
    "Shape",
    "ShapeIssue",
    "on_change",
    "register",
    "shape_models",
    "shape_names",
    "shape_union",
    "unregister",
]
