"""The contact-implicit trajectory of eq. (13) as a Pyomo model, built from the constraint table
`pivotspec.model.constraints` (model.md 2).

Knots k = 0..N carry the state (theta, p_y), the finger force (f_nP, f_tP) and the external
normal forces (f_nA, f_nB; the frictions are eliminated by the slipping law (4)). Intervals
k = 0..N-1 carry the rotation rate omega and the finger slip rates p_dot+ and p_dot-.
"""

from __future__ import annotations

from dataclasses import dataclass

import pyomo.core as pyo
from pyomo.mpec import Complementarity, complements

from pivotspec.model import Problem
from pivotspec.model import constraints as eq13

from .data import DataView, as_problem


@dataclass(frozen=True)
class _Eliminated:
    """f_tA or f_tB as the expression the slipping law (4) defines: coefficient * the normal force."""

    coefficient: float
    normal: pyo.Var

    def __getitem__(self, k):
        return self.coefficient * self.normal[k]


class ModelVars:
    """The trajectory quantities of a Pyomo model by name, as the constraint table reads them."""

    def __init__(self, m: pyo.ConcreteModel, prob: Problem):
        self._m = m
        self.f_tA = _Eliminated(prob.mu_A, m.f_nA)  # eq. (4): A slides down, friction up
        self.f_tB = _Eliminated(-prob.mu_B, m.f_nB)  # eq. (4): B slides away, friction toward the wall

    def __getattr__(self, name: str):
        return getattr(self._m, name)


def _variables(m: pyo.ConcreteModel, prob: Problem) -> None:
    m.K = pyo.Set(initialize=list(prob.knots), ordered=True)
    m.I = pyo.Set(initialize=list(prob.intervals), ordered=True)
    # cos and sin of theta are variables tied by one equation each (the "i_k in FK(x_k)" of 13b):
    # every other row becomes a polynomial, so its derivatives stay small and cheap
    initial = {"cos_theta": 1.0, "sin_theta": 0.0}
    for b in eq13.bounds(prob):
        index = m.K if b.over == "knot" else m.I
        hi = None if b.hi == float("inf") else b.hi
        m.add_component(b.var, pyo.Var(index, bounds=(b.lo, hi), initialize=initial.get(b.var), doc=b.doc))


def _rule(row: eq13.Row, v: ModelVars, prob: Problem):
    if row.sense == "==":
        return lambda m, k: row.expr(v, prob, k) == 0
    if row.sense == ">=":
        return lambda m, k: row.expr(v, prob, k) >= 0
    right = row.right
    assert right is not None  # the rows left are `perp` rows, which have a second function
    return lambda m, k: complements(row.expr(v, prob, k) >= 0, right(v, prob, k) >= 0)


def _constraints(m: pyo.ConcreteModel, prob: Problem) -> None:
    v = ModelVars(m, prob)
    for group in eq13.EQ13:
        rows = [r for r in group.rows if r.compiled and r.sense != "defines"]
        index = list(group.index(prob))
        if not rows or not index:  # e.g. an execution limit the spec does not set
            continue
        kind = Complementarity if rows[0].sense == "perp" else pyo.Constraint
        if len(rows) == 1:
            m.add_component(group.component, kind(index, rule=_rule(rows[0], v, prob)))
        else:
            m.add_component(
                group.component, kind(index, range(len(rows)), rule=_by_row([_rule(r, v, prob) for r in rows]))
            )


def _by_row(rules):
    """The rule of an index (knot k, row i) of a group's rows, from each row's rule."""
    return lambda m, k, i: rules[i](m, k)


def _boundary(m: pyo.ConcreteModel, prob: Problem) -> None:
    for fixed in eq13.boundary(prob):
        var = getattr(m, fixed.var)[fixed.knot]
        if isinstance(prob, DataView) and fixed.knot == 0:  # the start state is data: the engine pins it
            var.set_value(fixed.value)
        else:
            var.fix(fixed.value)


def tracking_cost(m: pyo.ConcreteModel, prob: Problem):
    """The benchmark cost (13a): sum_k (x_k - x_g)' Q (x_k - x_g) + u_k' R u_k, k = 0..N-1 (SI)."""
    q_theta, q_p = prob.Q
    r_n, r_t = prob.R
    cost = sum(
        q_theta * (m.theta[k] - prob.theta_goal) ** 2 + r_n * m.f_nP[k] ** 2 + r_t * m.f_tP[k] ** 2
        for k in prob.intervals
    )
    if prob.p_y_goal is not None:  # the paper has no p_y goal (Q_22 = 0, model.md 6 #9); ours is optional
        cost += sum(q_p * (m.p_y[k] - prob.p_y_goal) ** 2 for k in prob.intervals)
    return cost


def build_trajectory(prob: Problem | DataView) -> pyo.ConcreteModel:
    """A Pyomo model with every constraint of (13b), (13c): FK, equilibrium, finger, bounds, boundary;
    of a `DataView`, with its data as the variables `m.data` and the start state free (compile.data)."""
    m = pyo.ConcreteModel(name=prob.name)
    if isinstance(prob, DataView):
        m.data = prob.data
    view = as_problem(prob)
    _variables(m, view)
    _constraints(m, view)
    _boundary(m, view)
    return m
