"""Quantities in specs: SI numbers or unit strings (`"140 g"`, `"84 mm"`, `"90 deg"`), via pint.

Everything inside pivotspec is SI (m, kg, s, rad, N); conversion happens here, on load, once.
A unit string is exactly one number and one unit (`QUANTITY`); pint only converts the unit, so
that expressions (`2**3 g`, `140 g + 10 g`) and bare units (`g`) are refused, not evaluated.
"""

from __future__ import annotations

import math
import re
import shutil
import sys
import tempfile
import uuid
from functools import lru_cache
from pathlib import Path

from pydantic import BeforeValidator, Field
from pydantic.fields import FieldInfo

#: optional packages pint probes for at import and that unit conversion never uses; scipy is the
#: costly one: once anything imports it, Pyomo's deferred-import hook loads scipy.stats, .sparse,
#: .spatial and .integrate (0.6-1 s of every compile-solve, issue 15)
_PINT_UNUSED = ("scipy", "dask")


def _import_pint():
    """pint, imported with its unused optional packages hidden (pint then treats them as absent)."""
    hidden = [name for name in _PINT_UNUSED if name not in sys.modules]
    for name in hidden:
        # None marks a module absent: `import name` raises ImportError, find_spec gives None
        sys.modules[name] = None  # type: ignore[assignment]
    try:
        import pint
    finally:
        for name in hidden:
            del sys.modules[name]
    return pint


@lru_cache(maxsize=1)
def _registry():
    """pint's registry, its parsed definitions cached on disk: 0.02 s instead of 0.32 s per process.

    pint writes its cache files in place, so a process that reads them while another writes
    (processes started together, such as the test suite's workers) got a truncated pickle:
    `EOFError` in 2 of 36 processes started together on an empty cache. Hence a cache folder of
    our own that appears whole, by one rename of a folder built aside, and is only ever read.
    """
    pint = _import_pint()  # imported lazily: building the registry costs a few hundred ms
    import platformdirs  # a declared dependency; pint uses it for its own cache folder too

    root = platformdirs.user_cache_path("pivotspec", appauthor=False)
    folder = root / f"pint-{pint.__version__}"
    if folder.is_dir():
        try:
            return pint.UnitRegistry(cache_folder=folder)
        except Exception:  # noqa: BLE001 - unreadable (pint raises EOFError, UnpicklingError, ...): parse without
            _discard(folder)  # and let the next process build it anew
            return pint.UnitRegistry()
    try:
        root.mkdir(parents=True, exist_ok=True)
        build = Path(tempfile.mkdtemp(prefix=".building-", dir=root))
    except OSError:  # no writable cache: parse without
        return pint.UnitRegistry()
    try:
        registry = pint.UnitRegistry(cache_folder=build)
    except OSError:  # the cache could not be written (a full disk): parse without
        shutil.rmtree(build, ignore_errors=True)
        return pint.UnitRegistry()
    try:
        build.rename(folder)
    except OSError:  # another process renamed its folder first: the same content
        shutil.rmtree(build, ignore_errors=True)
    return registry


def _discard(folder: Path) -> None:
    """Remove a cache folder: renamed aside first, so that no process reads it half removed."""
    aside = folder.with_name(f".discarded-{uuid.uuid4().hex}")
    try:
        folder.rename(aside)
    except OSError:  # gone already
        return
    shutil.rmtree(aside, ignore_errors=True)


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


_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_FACTOR = r"[A-Za-z\u00b0\u00b5\u03bc\u03a9_]+(?:\s*(?:\^|\*\*)\s*-?\d+)?"  # a unit name, maybe ^n
_UNIT = rf"{_FACTOR}(?:\s*[*/]\s*{_FACTOR}|\s+{_FACTOR})*"
#: a unit string: one number, then one unit (names with integer powers, joined by * / or spaces)
QUANTITY = rf"^\s*({_NUMBER})\s*({_UNIT})\s*$"


def _pint_quantity(text: str):
    """A `QUANTITY` string as a pint quantity (ValueError for anything else)."""
    match = re.match(QUANTITY, text)
    if match is None:
        raise ValueError(text)
    registry = _registry()
    return registry.Quantity(float(match[1]), registry.Unit(match[2]))


def _parse(text: str, si: str | None) -> float:
    """The SI magnitude of a `QUANTITY` string (ValueError for anything else or a wrong dimension)."""
    quantity = _pint_quantity(text)
    return float((quantity.to(si) if si else quantity.to_base_units()).magnitude)


def to_si(value: object, dimension: str | None = None) -> float:
    """Convert a number (already SI) or a unit string to the SI magnitude of `dimension`.

    `dimension=None` accepts any unit and converts to SI base units (used by sweep ranges, whose
    dimension is checked later by the field they set). Raises ValueError saying what was expected.
    """
    _, si, example = DIMENSIONS[dimension] if dimension else ("", None, "140 g")
    expected = (
        f"a {dimension}: a number in {si} or a number with a unit such as '{example}'"
        if dimension
        else "a number or a quantity such as '140 g'"
    )
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        # TRY004: pydantic's validators report a ValueError as the field's error
        raise ValueError(f"expected {expected}")  # noqa: TRY004
    if isinstance(value, str):
        try:
            magnitude = _parse(value, si)
        except Exception:  # noqa: BLE001 - pint raises many types (undefined unit, dimensionality, syntax)
            hint = number_as_text_hint(value)  # a number YAML read as text: say so, not "cannot read"
            raise ValueError(
                f"expected {expected}{hint}" if hint else f"cannot read {value!r}; expected {expected}"
            ) from None
    else:
        magnitude = _float(value)
    if not math.isfinite(magnitude):
        raise ValueError(f"expected a finite {dimension}")
    return magnitude


def range_si(start: object, stop: object) -> tuple[float, float, str | None]:
    """A sweep range's ends as SI magnitudes and the SI base unit they share (None: two plain
    numbers, SI already). A plain number at one end is in the other's unit; two units of different
    dimensions are a ValueError. The unit goes onto the values, so that the field they set still
    checks its dimension (a mass swept from 1 m to 2 m was 1 to 2 kg)."""
    ends = [(value, _quantity(value)) for value in (start, stop)]
    units = {str(q.units) for _, q in ends if q is not None}
    if len(units) > 1:
        raise ValueError(
            f"start {start!r} and stop {stop!r} are quantities of different kinds; expected two of one kind"
        )
    magnitudes = [to_si(value) if q is None else float(q.magnitude) for value, q in ends]
    return magnitudes[0], magnitudes[1], units.pop() if units else None


def _quantity(value: object):
    """`value` in SI base units if it is a unit string (None for a number); ValueError as `to_si`."""
    if not isinstance(value, str) or number_as_text_hint(value):
        return None
    to_si(value)  # its message for a string that is no quantity
    return _pint_quantity(value).to_base_units()


def number_as_text_hint(text: str, integer: bool = False) -> str:
    """'; YAML reads 1e-3 as text, ...' if `text` is a finite number YAML 1.1 read as a string (a
    mantissa without a dot, or quotes), else ''; `integer`: the field takes an integer."""
    try:
        number = float(text)
    except ValueError:
        return ""
    if not math.isfinite(number):
        return ""
    if integer:
        return f"; YAML reads {text} as text, not a number: write {int(number)}" if number.is_integer() else ""
    mantissa = "" if "." in text else f" or {re.sub('[eE]', '.0e', text, count=1)}"
    return f"; YAML reads {text} as text, not a number: write {number!r}{mantissa}"


def _float(number: float) -> float:
    """A number as a float; an integer beyond a double's range (10**400) becomes inf, as 1e400 does."""
    try:
        return float(number)
    except OverflowError:
        return math.inf if number > 0 else -math.inf


def quantity(dimension: str, description: str, **constraints: float) -> tuple[BeforeValidator, FieldInfo]:
    """The pydantic metadata of a float field that accepts units of `dimension` and documents its SI
    unit: spread into `Annotated` (a call is no type, so it cannot be the annotation itself).

    Example: `mass: Annotated[float, *quantity("mass", "part mass", gt=0)]`.
    """
    si = DIMENSIONS[dimension][1]
    return (
        BeforeValidator(lambda v: _bounded(v, dimension, constraints), json_schema_input_type=float | str),
        # the bounds (gt, ge, lt, le) only; mypy cannot tell they are not the str keywords
        Field(description=f"{description} [{si}; unit strings accepted]", **constraints),  # type: ignore[call-overload]
    )


#: bound name -> (holds, words) for the messages of `_bounded`
_BOUND_WORDS = {
    "gt": (lambda v, b: v > b, "greater than"),
    "ge": (lambda v, b: v >= b, "greater than or equal to"),
    "lt": (lambda v, b: v < b, "less than"),
    "le": (lambda v, b: v <= b, "less than or equal to"),
}


def _bounded(value: object, dimension: str, constraints: dict) -> float:
    """The SI value of a quantity field, its bounds checked here to say them in the SI unit; a bare
    angle above its bound was most likely meant in degrees, and the message says so."""
    si_value, si = to_si(value, dimension), DIMENSIONS[dimension][1]
    for name, bound in constraints.items():
        holds, words = _BOUND_WORDS.get(name, (None, ""))
        if holds is None or holds(si_value, bound):
            continue
        if dimension == "angle" and isinstance(value, (int, float)) and name in ("lt", "le"):
            raise ValueError(
                f"expected at most {bound:.4g} rad ({math.degrees(bound):g} deg); bare numbers are radians: write "
                f"{value:g} deg"
            )
        raise ValueError(f"expected a value {words} {bound:.6g} {si}")
    return si_value
