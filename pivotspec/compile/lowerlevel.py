"""A linear lower level replaced by its KKT conditions (an MPEC block), reusable for any bilevel LP.

For the lower-level LP (``x`` = upper-level variables, fixed for the lower level)

    max_y  c(x) . y     s.t.  a_j(x) . y <= b_j(x)   (j = inequality rows, bounds on y included)
                              e_k(x) . y  = f_k(x)   (k = equality rows)

the KKT conditions, necessary and sufficient because the problem is an LP in y, are

    stationarity        c = sum_j w_j a_j + sum_k mu_k e_k
    dual feasibility    w_j >= 0,  mu_k free
    primal feasibility  b_j - a_j . y >= 0,  e_k . y = f_k
    complementarity     w_j * (b_j - a_j . y) = 0

``min c.y`` is handled as ``max (-c).y``, so the stationarity reads ``-c = A^T w + E^T mu``. The
multipliers are therefore the LP duals of the *max* form: ``w_j`` is the rate at which the lower
optimum of ``max c.y`` grows with ``b_j``; for a min problem the lower optimum of ``min c.y`` falls
by ``w_j`` per unit of ``b_j``.

Dual feasibility, primal feasibility and complementarity of row j together are one pyomo.mpec
pair ``complements(w_j >= 0, b_j - a_j . y >= 0)``; ``mpec.simple_nonlinear`` keeps both sides as
rows and adds the product.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import pyomo.core as pe
from pyomo.mpec import Complementarity, complements


def _as_list(y) -> list:
    """The lower-level variables as a flat list (an indexed Var in index order, or a list)."""
    return list(y.values()) if hasattr(y, "values") and callable(y.values) else list(y)


def _dot(coeffs: Sequence[Any], y: list) -> Any:
    if len(coeffs) != len(y):
        raise ValueError(f"row has {len(coeffs)} coefficients for {len(y)} lower-level variables")
    return sum(a * v for a, v in zip(coeffs, y) if not _is_zero(a))


class LowerLevelLP:
    """Add the KKT system of a lower-level LP to ``block`` as a sub-block named ``name``.

    Parameters
    ----------
    block: Pyomo block (or model) that receives the sub-block.
    name: name of the sub-block.
    y: lower-level variables (an indexed Var or a list of scalar Vars); they must exist already.
    c: objective coefficients, one per y (numbers or expressions of upper-level variables).
    sense: ``"max"`` or ``"min"``.
    rows: inequality rows ``(a_j, b_j)`` meaning ``a_j . y <= b_j`` (a_j one coefficient per y).
    eq_rows: equality rows ``(e_k, f_k)`` meaning ``e_k . y == f_k``.
    bounds_from_vars: also add the finite bounds of each y as rows (``-y <= -lb``, ``y <= ub``),
        so that their multipliers enter the stationarity; the Var bounds stay as they are.

    Attributes
    ----------
    block: the created sub-block, with ``w`` (row multipliers, >= 0), ``mu`` (equality multipliers,
        free), ``slack[j]`` (``b_j - a_j . y``), ``stationarity``, ``primal_eq``, ``compl``.
    y, c, rows, eq_rows, sense: the (completed) data, rows including the bound rows.
    row_names: a label per inequality row (``"row[j]"`` or ``"lb(y)"``/``"ub(y)"``).
    """

    def __init__(
        self,
        block: pe.Block,
        name: str,
        y,
        c: Sequence[Any],
        sense: str = "max",
        rows: Sequence[tuple[Sequence[Any], Any]] = (),
        eq_rows: Sequence[tuple[Sequence[Any], Any]] = (),
        bounds_from_vars: bool = True,
    ):
        if sense not in ("max", "min"):
            raise ValueError(f"sense must be 'max' or 'min', got {sense!r}")
        self.y = _as_list(y)
        if len(c) != len(self.y):
            raise ValueError(f"{len(c)} objective coefficients for {len(self.y)} variables")
        self.c = list(c)
        self.sense = sense
        self.rows = [(list(a), b) for a, b in rows]
        self.row_names = [f"row[{j}]" for j in range(len(self.rows))]
        if bounds_from_vars:
            self._add_bound_rows()
        self.eq_rows = [(list(e), f) for e, f in eq_rows]
        self.block = pe.Block(concrete=True)
        block.add_component(name, self.block)
        self._build()

    def _add_bound_rows(self) -> None:
        for i, var in enumerate(self.y):
            for bound, sign, label in ((var.lb, -1.0, "lb"), (var.ub, 1.0, "ub")):
                if bound is None:
                    continue
                coeffs = [0.0] * len(self.y)
                coeffs[i] = sign
                self.rows.append((coeffs, sign * bound))
                self.row_names.append(f"{label}({var.name})")

    def _build(self) -> None:
        blk, y = self.block, self.y
        J, K, N = range(len(self.rows)), range(len(self.eq_rows)), range(len(y))
        blk.w = pe.Var(J, within=pe.NonNegativeReals, initialize=0.0)
        blk.mu = pe.Var(K, initialize=0.0)
        blk.slack = pe.Expression(J, rule=lambda b, j: self.rows[j][1] - _dot(self.rows[j][0], y))
        blk.primal_eq = pe.Constraint(K, rule=lambda b, k: _dot(self.eq_rows[k][0], y) == self.eq_rows[k][1])
        sign = 1.0 if self.sense == "max" else -1.0

        def stationarity(b, i):
            # (sign*c) = A^T w + E^T mu, column i.
            terms = [self.rows[j][0][i] * b.w[j] for j in J if not _is_zero(self.rows[j][0][i])]
            terms += [self.eq_rows[k][0][i] * b.mu[k] for k in K if not _is_zero(self.eq_rows[k][0][i])]
            return sign * self.c[i] == sum(terms)

        blk.stationarity = pe.Constraint(N, rule=stationarity)
        blk.compl = Complementarity(J, rule=lambda b, j: complements(b.w[j] >= 0, b.slack[j] >= 0))

    @property
    def multipliers(self) -> list[float | None]:
        """Current values of the inequality-row multipliers ``w`` (row order)."""
        return [self.block.w[j].value for j in range(len(self.rows))]

    def objective_value(self) -> float:
        """``c . y`` at the current values (in the LP's own sense)."""
        return float(pe.value(_dot(self.c, self.y)))

    def numeric_data(self) -> dict[str, Any]:
        """The LP at the current upper-level values as floats: c, A, b, E, f, sense.

        For re-solving the lower level with an independent LP solver.
        """

        def val(expr):
            return float(pe.value(expr))

        return {
            "sense": self.sense,
            "c": [val(ci) for ci in self.c],
            "A": [[val(a) for a in row] for row, _ in self.rows],
            "b": [val(b) for _, b in self.rows],
            "E": [[val(e) for e in row] for row, _ in self.eq_rows],
            "f": [val(f) for _, f in self.eq_rows],
        }


def _is_zero(coeff: Any) -> bool:
    return isinstance(coeff, (int, float)) and coeff == 0
