"""Certification on the unscaled original model: is the returned point an MPEC solution point?

Relaxed products only guarantee about sqrt(eps) on each factor, and IPOPT's status speaks about the
*relaxed, scaled, presolved* NLP; so a point is judged here from the user's own constraints,
bounds and complementarity pairs, with the values loaded back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pyomo.core as pe

from .profiles import Tolerances
from .reformulation import Pair, Side


@dataclass
class Certificate:
    """Worst residuals of a point and which tolerances they break."""

    max_constraint_violation: float
    worst_constraint: str | None
    max_complementarity: float
    worst_pair: str | None
    max_bound_violation: float
    worst_bound: str | None
    failures: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.failures


def _value(expr) -> float:
    """Value of an expression (NaN if a variable has no value), never raising."""
    if expr is None:
        return math.nan
    val = pe.value(expr, exception=False)
    return math.nan if val is None else float(val)


def _worst(items) -> tuple[float, str | None]:
    """(largest residual, its name); NaN (an unset variable) counts as infinitely bad. A label is a
    name or a Pyomo component, named only if it is the worst (naming every row cost a Planner's
    re-solve a tenth of its time)."""
    worst, label = 0.0, None
    for residual, item in items:
        residual = math.inf if math.isnan(residual) else residual
        if residual > worst:
            worst, label = residual, item
    return worst, (label if label is None or isinstance(label, str) else label.name)


class PyomoValues:
    """(lower, body, upper) of rows and pair sides, evaluated by Pyomo (None bounds: -inf, inf)."""

    @staticmethod
    def row(con) -> tuple[float, float, float]:
        return (
            _value(con.lower) if con.has_lb() else -math.inf,
            _value(con.body),
            _value(con.upper) if con.has_ub() else math.inf,
        )

    @staticmethod
    def side(side: Side) -> tuple[float, float, float]:
        return (
            -math.inf if side.lower is None else _value(side.lower),
            _value(side.body),
            math.inf if side.upper is None else _value(side.upper),
        )


class CompiledValues:
    """The same triples from one CasADi function of the variables, built once by the SX translator
    (solve/translator.py: an independent route from the NL file the engine solves) and evaluated at
    the variables' current values: a Planner certifies every re-solve on the original model's rows
    in about a millisecond, where Pyomo's expression walk took 0.1 s (gear1-bilevel-mass)."""

    def __init__(self, rows, pairs: list[Pair]):
        import casadi as ca
        from pyomo.core.expr.visitor import identify_variables

        from .translator import _ToSX

        sides = [side for p in pairs for side in (p.first, p.second)]
        exprs = [e for con in rows for e in (con.lower, con.body, con.upper)] + [
            e for side in sides for e in (side.lower, side.body, side.upper)
        ]
        seen: dict[int, Any] = {}
        for e in exprs:
            if e is not None and not isinstance(e, (int, float)):
                for var in identify_variables(e, include_fixed=False):
                    seen.setdefault(id(var), var)
        self.variables = list(seen.values())
        x = ca.SX.sym("x", len(self.variables))
        sx = _ToSX({id(v): x[i] for i, v in enumerate(self.variables)})
        inf = {0: -math.inf, 2: math.inf}
        parts = [ca.SX(inf[i % 3]) if e is None else sx.translate(e) for i, e in enumerate(exprs)]
        self._f = ca.Function("pivotspec_certificate", [x], [ca.vertcat(*parts)])
        self._at = {id(o): 3 * i for i, o in enumerate([*rows, *sides])}
        # which bounds a row has: asked once, Pyomo rebuilds a row's bounded expression on every ask
        self._bounded = {id(con): (con.has_lb(), con.has_ub()) for con in rows}
        self._values = np.zeros(len(parts))

    def refresh(self) -> None:
        """Evaluate at the variables' current values (None: NaN)."""
        x = np.array([math.nan if v.value is None else v.value for v in self.variables], float)
        self._values = np.asarray(self._f(x)).ravel()

    def row(self, con) -> tuple[float, float, float]:
        i = self._at[id(con)]
        lo, body, up = self._values[i : i + 3]
        has_lb, has_ub = self._bounded[id(con)]
        return (float(lo) if has_lb else -math.inf, float(body), float(up) if has_ub else math.inf)

    def side(self, side: Side) -> tuple[float, float, float]:
        i = self._at[id(side)]
        lo, body, up = (float(v) for v in self._values[i : i + 3])
        return lo, body, up


def constraint_violations(model: pe.Block, rows=None, values=PyomoValues):
    """(violation, constraint) of every active constraint (of ``rows`` if given): distance of the body to
    [lower, upper]."""
    for con in model.component_data_objects(pe.Constraint, active=True, descend_into=True) if rows is None else rows:
        if not con.active:
            continue
        lo, body, up = values.row(con)
        yield max(lo - body, body - up, 0.0), con


def bound_violations(model: pe.Block, variables=None):
    """(violation, variable) of every variable (of ``variables`` if given) that has a value."""
    for var in model.component_data_objects(pe.Var, descend_into=True) if variables is None else variables:
        if var.value is None:
            continue
        lo = -math.inf if var.lb is None else var.lb
        up = math.inf if var.ub is None else var.ub
        yield max(lo - var.value, var.value - up, 0.0), var


def _slack(side: Side, values=PyomoValues) -> float:
    """Signed slack of a one-sided side: >= 0 when it holds."""
    lo, body, up = values.side(side)
    return body - lo if side.upper is None else up - body


def pair_residuals(pair: Pair, values=PyomoValues) -> tuple[float, float]:
    """(feasibility violation, complementarity residual) of a pair; both 0 exactly at a solution.

    Feasibility (a side's sign condition or box) is held to the constraint tolerance; the
    complementarity residual is the natural residual of the feasible part:

    * a >= 0 _|_ b >= 0:       violation max(-a, -b, 0), residual max(min(a, b), 0);
    * l <= v <= u _|_ g free:  violation dist(v, [l, u]), residual |v - mid(l, u, v - g)|;
    * an equality side:        |residual of the equality| (Pyomo reads such a pair as that equality).
    """
    first, second = pair.first, pair.second
    for side in (first, second):
        if side.is_equality:
            lo, body, _ = values.side(side)
            return abs(body - lo), 0.0
    if first.is_free or second.is_free:
        box, free = (second, first) if first.is_free else (first, second)
        lo, v, up = values.side(box)
        inside = min(max(v, lo), up)
        mid = min(max(lo, inside - values.side(free)[1]), up)
        return abs(v - inside), abs(inside - mid)
    a, b = _slack(first, values), _slack(second, values)
    return max(-a, -b, 0.0), max(min(a, b), 0.0)


def certify(
    model: pe.Block, pairs: list[Pair], tol: Tolerances, rows=None, variables=None, values=PyomoValues
) -> Certificate:
    """Residuals of the model's current values against the profile tolerances.

    ``rows`` and ``variables`` restrict the checks to the user's own components of a model that
    was transformed in place (default: every active constraint and every variable of ``model``);
    ``values`` evaluates them (a `CompiledValues` of those rows and pairs: refreshed here).
    """
    if isinstance(values, CompiledValues):
        values.refresh()
    residuals = [(pair_residuals(p, values), p.name) for p in pairs]
    cv, cv_name = _worst(
        [*constraint_violations(model, rows, values), *((feas, f"pair {name}") for (feas, _), name in residuals)]
    )
    cc, cc_name = _worst((comp, name) for (_, comp), name in residuals)
    bv, bv_name = _worst(bound_violations(model, variables))
    failures = []
    if cv > tol.constraint_violation:
        failures.append(f"constraint violation {cv:.3g} at {cv_name} > {tol.constraint_violation:g}")
    if cc > tol.complementarity:
        failures.append(f"complementarity residual {cc:.3g} at pair {cc_name} > {tol.complementarity:g}")
    if bv > tol.bound_violation:
        failures.append(f"bound violation {bv:.3g} at {bv_name} > {tol.bound_violation:g}")
    return Certificate(cv, cv_name, cc, cc_name, bv, bv_name, failures)
