"""Type dispatch so that one formula evaluates on floats, numpy arrays and Pyomo expressions.

Only trigonometry needs dispatch: every other formula in :mod:`pivotspec.mechanics` is built from
``+ - *`` and ``/`` by a number, which Python, numpy and Pyomo all overload.  Pyomo is imported lazily,
the first time a Pyomo object is met, so importing the mechanics package stays cheap and the package
stays a leaf (it imports nothing of pivotspec).
"""

from __future__ import annotations

import math
from numbers import Real
from typing import Any

import numpy as np

__all__ = ["as_array", "cos", "is_pyomo", "out", "sin"]


def is_pyomo(x: Any) -> bool:
    """True for Pyomo numeric objects (Var, Param, expression, NumericConstant)."""
    return hasattr(x, "is_potentially_variable") and not isinstance(x, (Real, np.ndarray))


def _pyomo_trig():
    from pyomo.core.expr import cos as pcos
    from pyomo.core.expr import sin as psin

    return psin, pcos


def sin(x: Any) -> Any:
    """sin for floats (math), Pyomo objects (pyomo.core.expr.sin) and anything else (numpy)."""
    if isinstance(x, Real) and not isinstance(x, np.generic):
        return math.sin(x)
    if is_pyomo(x):
        return _pyomo_trig()[0](x)
    return np.sin(x)


def cos(x: Any) -> Any:
    """cos for floats (math), Pyomo objects (pyomo.core.expr.cos) and anything else (numpy)."""
    if isinstance(x, Real) and not isinstance(x, np.generic):
        return math.cos(x)
    if is_pyomo(x):
        return _pyomo_trig()[1](x)
    return np.cos(x)


def as_array(*xs: Any) -> list[np.ndarray]:
    """Broadcast numeric inputs to float arrays (closed forms are numpy/float only)."""
    for x in xs:
        if is_pyomo(x):
            raise TypeError("closed-form margins are float/numpy only; use the *_rows functions for Pyomo expressions")
    return list(np.broadcast_arrays(*[np.asarray(x, dtype=float) for x in xs]))


def out(x: np.ndarray) -> Any:
    """Return a Python float for 0-d results, the array otherwise."""
    x = np.asarray(x)
    return float(x) if x.ndim == 0 else x
