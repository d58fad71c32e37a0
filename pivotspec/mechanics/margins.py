"""Frictional-stability margins: lower-level LP rows and closed forms (model.md 3.1-3.4, 3.6, 4).

Every lower level is a one-dimensional LP in a scalar y >= 0 (eps, r or delta):

    maximise y  subject to  a_j * y <= b_j   (j = 1..m; the last row is always -y <= 0)

The "+" LP measures the tolerable change in the "+" direction (lighter part / CoM away from the
wall / larger wall friction), the "-" LP the change in the "-" direction; both optima are reported
as non-negative numbers.  The ``*_rows`` functions return the rows (a_j, b_j) as expressions that
evaluate on floats, numpy arrays and Pyomo expressions, so the compiler (KKT of eq. (16)), the
checker (CVXPY) and the tests share them.  KKT stationarity (16d,e) reads -1 + sum_j w_j a_j = 0.

The closed forms (``*_margins``) are float/numpy only; they return nan where the LP is infeasible
(the nominal point itself has lost a contact, model.md 3.6 item 5) and inf where it is unbounded.

Arguments throughout: ``pos`` from ``fk`` (m, relative to B), ``f_x, f_y`` world finger force (N)
from ``finger_force``, ``mu_A, mu_B`` wall and floor friction coefficients, ``mg`` signed weight
(N, < 0).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from ._dispatch import as_array, is_pyomo, out
from .kinematics import D, Positions, finger_moment

__all__ = [
    "MarginLP",
    "Row",
    "binding_row",
    "cap_active",
    "com_R",
    "com_margins",
    "com_rows",
    "finger_margin",
    "friction_b",
    "friction_margins",
    "friction_rows",
    "lp1d_max",
    "mass_b",
    "mass_margins",
    "mass_rows",
    "slacks",
    "stationarity",
]


class Row(NamedTuple):
    """One lower-level LP row a * y <= b; ``name`` is "A", "B" (contact kept), "cap" or "nonneg"."""

    a: Any
    b: Any
    name: str


@dataclass(frozen=True)
class MarginLP:
    """The "+" and "-" lower-level LPs of one uncertainty type at one knot (model.md 3.3, 3.4).

    Each LP: maximise y s.t. a_j y <= b_j for the rows in ``plus`` / ``minus`` (non-negativity
    included as the row (-1, 0)).  ``kind`` is "mass" (y = eps, N), "com" (y = r, m) or "friction"
    (y = delta_A, dimensionless; pivotspec's own extension, model.md 4).  ``terms`` holds the
    named right-hand sides the rows are built from ({"b1", "b2"}, {"R_A", "R_B"}, {"absD", "b2"}).
    """

    kind: str
    plus: tuple[Row, ...]
    minus: tuple[Row, ...]
    terms: dict[str, Any] = field(default_factory=dict)  # b1, b2 / R_A, R_B / absD, b2

    @property
    def A_plus(self) -> tuple[Any, ...]:
        return tuple(r.a for r in self.plus)

    @property
    def b_plus(self) -> tuple[Any, ...]:
        return tuple(r.b for r in self.plus)

    @property
    def A_minus(self) -> tuple[Any, ...]:
        return tuple(r.a for r in self.minus)

    @property
    def b_minus(self) -> tuple[Any, ...]:
        return tuple(r.b for r in self.minus)

    def rows(self, sign: str) -> tuple[Row, ...]:
        """The rows of the "+" or "-" LP."""
        if sign == "+":
            return self.plus
        if sign == "-":
            return self.minus
        raise ValueError(f"sign must be '+' or '-', got {sign!r}")


def _is_inf(x: Any) -> bool:
    return not is_pyomo(x) and np.ndim(x) == 0 and math.isinf(float(x))


def _default_cap(mg: Any) -> Any:
    # eps_max = |mg| = -mg (mg < 0, model.md 3.6 item 1); written without abs() so it stays Pyomo-smooth
    return -mg


# --------------------------------------------------------------------------------------------
# Mass uncertainty, paper eqs. (6)-(10), model.md 3.1, 3.3, 3.4, 3.6 item 1
# --------------------------------------------------------------------------------------------


def mass_b(pos: Positions, f_x: Any, f_y: Any, mu_A: Any, mg: Any) -> tuple[Any, Any]:
    """Right-hand sides (N) of the mass-uncertainty rows (model.md 3.1, eqs. (9), (10)).

    b1 = C_x mg + P_x f_y - P_y f_x: contact A is kept iff -C_x eps <= b1 (eq. 9, multiplied form);
    b2 = mu_A f_x - f_y - mg: contact B is kept iff eps <= b2 (eq. 10).
    At a nominal equilibrium b1 = |D| f_nA and b2 = (1 + mu_A mu_B) f_nB (model.md 3.7).
    """
    b1 = pos.C_x * mg + finger_moment(pos, f_x, f_y)
    b2 = mu_A * f_x - f_y - mg
    return b1, b2


def mass_rows(pos: Positions, f_x: Any, f_y: Any, mu_A: Any, mg: Any, eps_max: Any = None) -> MarginLP:
    """Lower-level LP rows for mass uncertainty eps (N) (model.md 3.3 table, 3.4 explicit rows).

    "+" (lighter): -C_x eps <= b1, eps <= b2, eps <= eps_max, -eps <= 0.
    "-" (heavier): C_x eps <= b1, -eps <= b2, eps <= eps_max, -eps <= 0.
    eps_max defaults to |mg| (model.md 3.6 item 1); eps_max = inf drops the cap row (paper's 3 rows,
    unbounded "-" LP when C_x <= 0).
    """
    b1, b2 = mass_b(pos, f_x, f_y, mu_A, mg)
    cap = _default_cap(mg) if eps_max is None else eps_max
    C_x = pos.C_x
    capr = () if _is_inf(cap) else (Row(1.0, cap, "cap"),)
    plus = (Row(-C_x, b1, "A"), Row(1.0, b2, "B"), *capr, Row(-1.0, 0.0, "nonneg"))
    minus = (Row(C_x, b1, "A"), Row(-1.0, b2, "B"), *capr, Row(-1.0, 0.0, "nonneg"))
    return MarginLP("mass", plus, minus, {"b1": b1, "b2": b2})


def mass_margins(pos: Positions, f_x: Any, f_y: Any, mu_A: Any, mg: Any, eps_max: Any = None) -> tuple[Any, Any]:
    """Closed-form mass margins (eps_plus, eps_minus) in N (model.md 3.3, with the cap of 3.6 item 1).

    eps_plus  = min(b2, b1/|C_x| if C_x < 0, eps_max)   tolerable *lightening*
    eps_minus = min(b1/C_x if C_x > 0, eps_max)         tolerable *extra weight*
    nan where the LP is infeasible, inf only if eps_max = inf and the LP is unbounded.  Float/numpy.
    """
    b1, b2 = mass_b(pos, f_x, f_y, mu_A, mg)
    cap = _default_cap(mg) if eps_max is None else eps_max
    C, b1, b2, cap = as_array(pos.C_x, b1, b2, cap)
    with np.errstate(divide="ignore", invalid="ignore"):
        plus = np.minimum(np.minimum(b2, cap), np.where(C < 0, b1 / np.where(C < 0, -C, 1.0), np.inf))
        minus = np.minimum(cap, np.where(C > 0, b1 / np.where(C > 0, C, 1.0), np.inf))
    lp = mass_rows(pos, f_x, f_y, mu_A, mg, eps_max)
    return _mask_infeasible(plus, lp.plus), _mask_infeasible(minus, lp.minus)


# --------------------------------------------------------------------------------------------
# CoM uncertainty, paper eqs. (11)-(12), model.md 3.2, 3.3, 3.4
# --------------------------------------------------------------------------------------------


def com_R(pos: Positions, f_x: Any, f_y: Any, mu_A: Any, mg: Any, variant: str = "sum") -> tuple[Any, Any]:
    """Bounds (R_A, R_B) in m on the world-x CoM shift r that keep both contacts (model.md 3.2).

    R_A = (P_y f_x - P_x f_y)/mg - C_x                                       (12a)  r <= R_A
    R_B = -C_x - [D/(1+mu_A) (-f_x - f_y - mg) - P_y f_x + P_x f_y]/mg       (12b)  r >= R_B
    (12b) comes from the *sum* (11a)+(11b) with f_nA from (11c) (model.md 1.6 item 7) and needs
    mu_B < 1.  ``variant="11b"`` (pivotspec option, model.md 6 #12) takes f_nB from (11b) alone:
    R_B = [mu_A b1 + D (-mg - f_y)] / (-mu_A mg), valid for any mu_B (needs mu_A > 0).  (11a) alone
    gives no lower bound on r at all (see docs/mechanics.md), so it is not offered.
    """
    M_P = finger_moment(pos, f_x, f_y)
    R_A = -M_P / mg - pos.C_x
    Dv = D(pos, mu_A)
    if variant == "sum":
        R_B = -pos.C_x - (Dv / (1 + mu_A) * (-f_x - f_y - mg) + M_P) / mg
    elif variant == "11b":
        b1 = pos.C_x * mg + M_P
        R_B = (mu_A * b1 + Dv * (-mg - f_y)) / (-mu_A * mg)
    else:
        raise ValueError(f"variant must be 'sum' or '11b', got {variant!r}")
    return R_A, R_B


def _check_mu_B(mu_B: Any, variant: str) -> None:
    if variant == "sum" and not is_pyomo(mu_B) and np.any(np.asarray(mu_B, dtype=float) >= 1):
        raise ValueError("CoM margin (12b) needs mu_B < 1 (model.md 3.6 item 4); use variant='11b'")


def com_rows(
    pos: Positions, f_x: Any, f_y: Any, mu_A: Any, mu_B: Any, mg: Any, variant: str = "sum", r_max: Any = None
) -> MarginLP:
    """Lower-level LP rows for CoM uncertainty r (m) (model.md 3.3 table, 3.4 CoM rows).

    "+" (CoM away from the wall): r <= R_A, -r <= -R_B, -r <= 0.
    "-" (toward the wall):       -r <= R_A, r <= -R_B, -r <= 0.
    Optional cap r <= r_max (m), inserted before the non-negativity row.  mu_B is only validated
    (mu_B < 1 for the paper's (12b)).
    """
    _check_mu_B(mu_B, variant)
    R_A, R_B = com_R(pos, f_x, f_y, mu_A, mg, variant)
    capr = () if r_max is None or _is_inf(r_max) else (Row(1.0, r_max, "cap"),)
    plus = (Row(1.0, R_A, "A"), Row(-1.0, -R_B, "B"), *capr, Row(-1.0, 0.0, "nonneg"))
    minus = (Row(-1.0, R_A, "A"), Row(1.0, -R_B, "B"), *capr, Row(-1.0, 0.0, "nonneg"))
    return MarginLP("com", plus, minus, {"R_A": R_A, "R_B": R_B})


def com_margins(
    pos: Positions, f_x: Any, f_y: Any, mu_A: Any, mu_B: Any, mg: Any, variant: str = "sum", r_max: Any = None
) -> tuple[Any, Any]:
    """Closed-form CoM margins (r_plus, r_minus) in m (model.md 3.3): r+ = R_A, r- = -R_B.

    At a nominal equilibrium r+ = |D| f_nA/|mg| and r- = (1-mu_B)|D| f_nB/((1+mu_A)|mg|).
    Capped by r_max if given; nan where the LP is infeasible.  Float/numpy.
    """
    lp = com_rows(pos, f_x, f_y, mu_A, mu_B, mg, variant, r_max)
    R_A, R_B = com_R(pos, f_x, f_y, mu_A, mg, variant)
    cap = math.inf if r_max is None else r_max
    R_A, R_B, cap = as_array(R_A, R_B, cap)
    return (_mask_infeasible(np.minimum(R_A, cap), lp.plus), _mask_infeasible(np.minimum(-R_B, cap), lp.minus))


# --------------------------------------------------------------------------------------------
# Friction-coefficient uncertainty: pivotspec's own extension, NOT in the paper (model.md 4)
# --------------------------------------------------------------------------------------------


def friction_b(pos: Positions, f_x: Any, f_y: Any, mu_A: Any, mg: Any) -> tuple[Any, Any]:
    """(|D|, b2): right-hand sides of the wall-friction rows (pivotspec extension, model.md 4).

    |D| = -D (m): f_nA = b1/(|D| + delta_A w s) >= 0 iff A_x delta_A <= |D| (never binding for
    delta_A > -mu_A - cot(theta)).  b2 = mu_A f_x - f_y - mg (N): B kept iff -f_x delta_A <= b2.
    """
    _, b2 = mass_b(pos, f_x, f_y, mu_A, mg)
    return -D(pos, mu_A), b2


def friction_rows(pos: Positions, f_x: Any, f_y: Any, mu_A: Any, mg: Any, delta_max: Any = None) -> MarginLP:
    """LP rows for wall-friction uncertainty mu_A -> mu_A + delta_A (dimensionless).

    pivotspec's own extension (model.md 4), not from the paper.
    "+" (larger mu_A):  A_x d <= |D|, -f_x d <= b2, d <= delta_max, -d <= 0.
    "-" (smaller mu_A): -A_x d <= |D|, f_x d <= b2, d <= delta_max, -d <= 0.
    delta_max defaults to mu_A (a coefficient cannot drop below 0; symmetric for "+").
    Floor-friction uncertainty delta_B loses no contact in this model (model.md 4), so it has no rows.
    """
    absD, b2 = friction_b(pos, f_x, f_y, mu_A, mg)
    cap = mu_A if delta_max is None else delta_max
    capr = () if _is_inf(cap) else (Row(1.0, cap, "cap"),)
    plus = (Row(pos.A_x, absD, "A"), Row(-f_x, b2, "B"), *capr, Row(-1.0, 0.0, "nonneg"))
    minus = (Row(-pos.A_x, absD, "A"), Row(f_x, b2, "B"), *capr, Row(-1.0, 0.0, "nonneg"))
    return MarginLP("friction", plus, minus, {"absD": absD, "b2": b2})


def friction_margins(pos: Positions, f_x: Any, f_y: Any, mu_A: Any, mg: Any, delta_max: Any = None) -> tuple[Any, Any]:
    """Closed-form wall-friction margins (delta_plus, delta_minus), dimensionless.

    pivotspec's own extension (model.md 4).  delta_plus = min(b2/|f_x| if f_x < 0,
    |D|/A_x if A_x > 0, delta_max); delta_minus = min(b2/f_x if f_x > 0, |D|/|A_x| if A_x < 0,
    delta_max).  nan where infeasible.  Float/numpy.
    """
    lp = friction_rows(pos, f_x, f_y, mu_A, mg, delta_max)
    absD, b2 = friction_b(pos, f_x, f_y, mu_A, mg)
    cap = mu_A if delta_max is None else delta_max
    fx, Ax, absD, b2, cap = as_array(f_x, pos.A_x, absD, b2, cap)

    def ratio(num, den, cond):
        return np.where(cond, num / np.where(cond, den, 1.0), np.inf)

    with np.errstate(divide="ignore", invalid="ignore"):
        plus = np.minimum.reduce([ratio(b2, -fx, fx < 0), ratio(absD, Ax, Ax > 0), cap])
        minus = np.minimum.reduce([ratio(b2, fx, fx > 0), ratio(absD, -Ax, Ax < 0), cap])
    return _mask_infeasible(plus, lp.plus), _mask_infeasible(minus, lp.minus)


# --------------------------------------------------------------------------------------------
# The finger's own friction margin (pivotspec's execution extension, docs/execution.md E6)
# --------------------------------------------------------------------------------------------


def finger_margin(f_nP: Any, f_tP: Any, mu_P: Any) -> Any:
    """Tolerable relative decrease of the finger friction, 1 - |f_tP| / (mu_P f_nP) [-].

    0 means the finger force sits on its friction cone (the finger slides, or is about to); 1 a
    purely normal push. nan where f_nP = 0 (no contact force: no cone to measure). Float/numpy.
    """
    n, t = as_array(f_nP, f_tP)
    with np.errstate(divide="ignore", invalid="ignore"):
        return out(np.where(n > 0, 1.0 - np.abs(t) / (mu_P * np.where(n > 0, n, 1.0)), np.nan))


def planned_finger_mu(mu_P: Any, m_P: float | None) -> Any:
    """The finger friction a plan's slip law and cone (5) use, (1 - m_P) mu_P [-] (docs/execution.md
    E1): planned with it, the real finger keeps the relative margin m_P of `finger_margin`; mu_P
    itself without a margin (m_P None). Floats and Pyomo expressions (mu_P may be a data variable).
    """
    return mu_P if m_P is None else (1.0 - m_P) * mu_P


# --------------------------------------------------------------------------------------------
# Dispatch and generic one-dimensional LP tools (float/numpy)
# --------------------------------------------------------------------------------------------


def _bounds(rows: Sequence[Row]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    arrs = as_array(*[r.a for r in rows], *[r.b for r in rows])
    m = len(rows)
    a, b = np.stack(arrs[:m]), np.stack(arrs[m:])
    with np.errstate(divide="ignore", invalid="ignore"):
        q = b / np.where(a != 0, a, 1.0)
    upper = np.where(a > 0, q, np.inf)
    lower = np.where(a < 0, q, -np.inf)
    ok0 = np.all(np.where(a == 0, b >= 0, True), axis=0)
    return upper, lower, ok0


def _feasible(rows: Sequence[Row]) -> np.ndarray:
    upper, lower, ok0 = _bounds(rows)
    return ok0 & (np.max(lower, axis=0) <= np.min(upper, axis=0))


def _mask_infeasible(value: np.ndarray, rows: Sequence[Row]) -> Any:
    return out(np.where(_feasible(rows), value, np.nan))


def lp1d_max(rows: Sequence[Row]) -> Any:
    """Optimum of max y s.t. a_j y <= b_j (float/numpy, vectorised): min_{a_j>0} b_j/a_j.

    Returns nan if infeasible, inf if unbounded.  Generic: independent of the uncertainty type.
    """
    upper, lower, ok0 = _bounds(rows)
    hi, lo = np.min(upper, axis=0), np.max(lower, axis=0)
    return out(np.where(ok0 & (lo <= hi), hi, np.nan))


def binding_row(rows: Sequence[Row]) -> Any:
    """Index of the row that attains the optimum of ``lp1d_max`` (first on ties), -1 if unbounded."""
    upper, _, _ = _bounds(rows)
    idx = np.where(np.isfinite(np.min(upper, axis=0)), np.argmin(upper, axis=0), -1)
    return int(idx) if np.ndim(idx) == 0 else idx


def cap_active(rows: Sequence[Row], rtol: float = 1e-12) -> Any:
    """True where the cap row attains the LP optimum (cap active, model.md 3.6 item 1 asks to report it)."""
    names = [r.name for r in rows]
    if "cap" not in names:
        return False if np.ndim(rows[0].b) == 0 else np.zeros(np.shape(rows[0].b), dtype=bool)
    upper, _, _ = _bounds(rows)
    j = names.index("cap")
    hi = np.min(upper, axis=0)
    act = upper[j] <= hi + rtol * np.maximum(np.abs(hi), 1.0)
    return bool(act) if np.ndim(act) == 0 else act


def stationarity(rows: Sequence[Row], w: Sequence[Any]) -> Any:
    """KKT stationarity of the lower level (eq. 16d/e): -1 + sum_j w_j a_j (zero at a KKT point)."""
    total = -1.0
    for r, wj in zip(rows, w, strict=True):
        total = total + wj * r.a
    return total


def slacks(rows: Sequence[Row], y: Any) -> list[Any]:
    """Primal slacks b_j - a_j y (>= 0 when feasible; complementary to w_j in eq. 16a-c)."""
    return [r.b - r.a * y for r in rows]
