"""Quantities in specs: SI numbers or unit strings (`"140 g"`, `"84 mm"`, `"90 deg"`), via pint.

Everything inside pivotspec is SI (m, kg, s, rad, N); conversion happens here, on load, once.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Annotated

from pydantic import BeforeValidator, Field


@lru_cache(maxsize=1)
def _registry():
    import pint  # imported lazily: building the registry costs a few hundred ms

    return pint.UnitRegistry()


# dimension name -> (pint dimensionality, SI unit, an example users can copy)
DIMENSIONS = {
    "length": ("[length]", "m", "84 mm"),
    "mass": ("[mass]", "kg", "140 g"),
    "time": ("[time]", "s", "0.1 s"),
    "angle": ("", "rad", "90 deg"),
    "angular velocity": ("1/[time]", "rad/s", "45 deg/s"),
    "force": ("[force]", "N", "2 N"),
    "acceleration": ("[acceleration]", "m/s^2", "-9.81 m/s^2"),
    "velocity": ("[velocity]", "m/s", "20 mm/s"),
    "force rate": ("[force]/[time]", "N/s", "20 N/s"),
    "angular acceleration": ("1/[time]**2", "rad/s^2", "2 rad/s^2"),
}


def to_si(value: object, dimension: str | None = None) -> float:
    """Convert a number (already SI) or a unit string to the SI magnitude of `dimension`.

    `dimension=None` accepts any unit and converts to SI base units (used by sweep ranges, whose
    dimension is checked later by the field they set). Raises ValueError saying what was expected.
    """
    _, si, example = DIMENSIONS[dimension] if dimension else ("", None, "140 g")
    expected = f"a {dimension}: a number in {si} or a string such as '{example}'" if dimension else "a number or a quantity such as '140 g'"
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ValueError(f"expected {expected}")
    if isinstance(value, str):
        try:
            quantity = _registry().Quantity(value.strip())
            magnitude = float((quantity.to(si) if si else quantity.to_base_units()).magnitude)
        except Exception:  # pint raises many types (undefined unit, dimensionality, syntax)
            raise ValueError(f"cannot read {value!r}; expected {expected}") from None
    else:
        magnitude = float(value)
    if not math.isfinite(magnitude):
        raise ValueError(f"expected a finite {dimension}")
    return magnitude


def quantity(dimension: str, description: str, **constraints):
    """A float field type that accepts units of `dimension` and documents its SI unit.

    Example: `quantity("mass", "part mass", gt=0)`.
    """
    si = DIMENSIONS[dimension][1]
    return Annotated[
        float,
        BeforeValidator(lambda v: to_si(v, dimension), json_schema_input_type=float | str),
        Field(description=f"{description} [{si}; unit strings accepted]", **constraints),
    ]

