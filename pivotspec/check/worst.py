"""`worst_check`: one `Check` from per-knot (or per-interval) violations."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import numpy as np

from pivotspec.model import Check

from .tolerances import Tolerance


def worst_check(
    name: str,
    violation: Sequence[float] | np.ndarray,
    tol: Tolerance,
    unit: str,
    *,
    at: Literal["knot", "interval"],
    index: Sequence[int] | np.ndarray | None = None,
    detail: str = "",
) -> Check:
    """A check from non-negative violations per knot or interval: fails where the largest exceeds tol.

    NaN counts as the worst possible value (a residual that cannot be evaluated never passes).
    """
    v = np.asarray(violation, dtype=float)
    index = list(range(len(v))) if index is None else list(index)
    if v.size == 0:
        return Check(name=name, value=0.0, tolerance=tol.value, unit=unit, verdict="pass", knot=None, at=None,
                     source=tol.source, detail=detail)  # fmt: skip
    i = int(np.argmax(np.where(np.isnan(v), np.inf, v)))
    value = float(v[i])
    ok = math.isfinite(value) and value <= tol.value
    where = index[i] if value != 0 else None  # an exact zero everywhere has no worst place
    return Check(name=name, value=value if math.isfinite(value) else None, tolerance=tol.value, unit=unit,
                 verdict="pass" if ok else "fail", knot=where, at=None if where is None else at, source=tol.source,
                 detail=detail if math.isfinite(value) else f"{detail}; value is {value}".lstrip("; "))  # fmt: skip
