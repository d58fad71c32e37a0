"""`Shape`, the spec model every part's side view derives from, and the registry itself (no shape
is defined here)."""

from __future__ import annotations

import typing
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, ClassVar, Union

from pydantic import Field

from pivotspec import mechanics
from pivotspec.registry import Registry

from .._model import _Model
from ..units import quantity

PositiveLength = typing.Annotated[float, *quantity("length", "a positive length", gt=0)]
#: at most 1000 kg: every solver and check tolerance is absolute (1e-7 N), which forces of 1e4 N
#: still resolve in double precision and forces of 1e21 N (a 1e20 kg part) do not
Mass = typing.Annotated[float, *quantity("mass", "mass of the part, at most 1000 kg", gt=0, le=1000)]
#: every shape's last field (the replay extrudes the side view by it)
Depth = typing.Annotated[PositiveLength, Field(description="out-of-plane extent, used by the replay only [m]")]

#: (field path inside `object`, what was expected, the bad value), as spec.physical reports it
ShapeIssue = tuple[tuple[str | int, ...], str, object]


class Shape(_Model):
    """The part of a spec (`object:`): its side view, mass and depth.

    A subclass declares `shape: Literal["<name>"]` (the tag the spec's union dispatches on), its
    dimensions, `depth: Depth = 0.02` last, and implements `geometry` and `dimensions`; `issues`
    holds the checks that need several of its fields together.
    """

    #: the field an issue names when the part is too small for double precision (spec.physical)
    size_field: ClassVar[str]

    shape: str
    mass: Mass
    if TYPE_CHECKING:  # every shape declares it, last (pydantic orders a base's fields first)
        depth: float

    def geometry(self) -> mechanics.Geometry:
        """The side view in the body frame F_B (origin B, SI), built from `mechanics.Rect`s."""
        raise NotImplementedError

    def dimensions(self) -> str:
        """Its sizes in mm, as the `validate` table shows them (`84 x 20 mm`)."""
        raise NotImplementedError

    def issues(self) -> list[ShapeIssue]:
        """What no single field shows (a layout `geometry` cannot build); empty when it can build it.
        By default the reason `geometry` gives (its ValueError), at `size_field`; a shape says it in
        its own words by overriding this."""
        try:
            self.geometry()
        except ValueError as exc:
            return [((self.size_field,), str(exc), self.dimensions())]
        except ZeroDivisionError:  # sizes too small for double precision: spec.physical names them
            return []
        return []


_REGISTRY: Registry[type[Shape]] = Registry("shape", missing=ValueError)


def _tag(cls: type[Shape]) -> str:
    """The `shape:` value of `cls`, from its `Literal` annotation."""
    (name,) = typing.get_args(cls.model_fields["shape"].annotation)
    return name


def register(cls: type[Shape]) -> type[Shape]:
    """Class decorator: make the shape `cls` a value of the spec's `object` (a name is registered once)."""
    _REGISTRY.add(_tag(cls), cls)
    return cls


def unregister(name: str) -> None:
    """Forget the shape `name` (tests that register a shape of their own clean up with it)."""
    _REGISTRY.remove(name)


def shape_models() -> tuple[type[Shape], ...]:
    """Every registered shape's model, in registration order (box, peg, then any added)."""
    return _REGISTRY.entries()


def shape_names() -> list[str]:
    """The registered `shape:` values, in registration order."""
    return list(_REGISTRY.names())


def shape_union() -> Any:
    """The union of the registered shapes' models, for a field discriminated on `shape`."""
    return Union[shape_models()]  # noqa: UP007  a runtime tuple of types has no `|` form


def on_change(listener: Callable[[], None]) -> None:
    """Call `listener` after every register and unregister: the spec rebuilds its `object` field
    with it (spec/models.py), which this package, below the spec, cannot import."""
    _REGISTRY.listeners.append(listener)
