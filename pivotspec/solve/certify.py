"""Certification on the unscaled original model: is the returned point an MPEC solution point?

Relaxed products only guarantee about sqrt(eps) on each factor, and IPOPT's status speaks about the
*relaxed, scaled, presolved* NLP; so a point is judged here from the user's own constraints,
bounds and complementarity pairs, with the values loaded back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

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
    """(largest residual, its name); NaN (an unset variable) counts as infinitely bad."""
    worst, name = 0.0, None
    for residual, label in items:
        residual = math.inf if math.isnan(residual) else residual
        if residual > worst:
            worst, name = residual, label
    return worst, name


def constraint_violations(model: pe.Block, rows=None):
    """(violation, name) of every active constraint (of ``rows`` if given): distance of the body to [lower, upper]."""
    for con in model.component_data_objects(pe.Constraint, active=True, descend_into=True) if rows is None else rows:
        if not con.active:
            continue
        body = _value(con.body)
        lo = _value(con.lower) if con.has_lb() else -math.inf
        up = _value(con.upper) if con.has_ub() else math.inf
        yield max(lo - body, body - up, 0.0), con.name


def bound_violations(model: pe.Block, variables=None):
    """(violation, name) of every variable (of ``variables`` if given) that has a value."""
    for var in model.component_data_objects(pe.Var, descend_into=True) if variables is None else variables:
        if var.value is None:
            continue
        lo = -math.inf if var.lb is None else var.lb
        up = math.inf if var.ub is None else var.ub
        yield max(lo - var.value, var.value - up, 0.0), var.name


def _slack(side: Side) -> float:
    """Signed slack of a one-sided side: >= 0 when it holds."""
    body = _value(side.body)
    return body - _value(side.lower) if side.upper is None else _value(side.upper) - body


def pair_residuals(pair: Pair) -> tuple[float, float]:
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
            return abs(_value(side.body) - _value(side.lower)), 0.0
    if first.is_free or second.is_free:
        box, free = (second, first) if first.is_free else (first, second)
        lo, up, v = _value(box.lower), _value(box.upper), _value(box.body)
        inside = min(max(v, lo), up)
        mid = min(max(lo, inside - _value(free.body)), up)
        return abs(v - inside), abs(inside - mid)
    a, b = _slack(first), _slack(second)
    return max(-a, -b, 0.0), max(min(a, b), 0.0)


def certify(model: pe.Block, pairs: list[Pair], tol: Tolerances, rows=None, variables=None) -> Certificate:
    """Residuals of the model's current values against the profile tolerances.

    ``rows`` and ``variables`` restrict the checks to the user's own components of a model that
    was transformed in place (default: every active constraint and every variable of ``model``).
    """
    residuals = [(pair_residuals(p), p.name) for p in pairs]
    cv, cv_name = _worst(
        [*constraint_violations(model, rows), *((feas, f"pair {name}") for (feas, _), name in residuals)]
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
