"""Backend ``translator``: Pyomo expressions -> CasADi SX directly (no NL file).

The automatic fallback for what ``import_nl`` rejects (asinh/acosh/atanh, ``Expr_if``, ...), and
an independent second route for cross-checking the NL route. No presolve, no scaling: variables
and rows keep their Pyomo meaning one to one.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pyomo.core as pe
from pyomo.common.numeric_types import native_numeric_types
from pyomo.core.expr import numeric_expr as nx
from pyomo.core.expr import relational_expr as rx
from pyomo.core.expr.visitor import StreamBasedExpressionVisitor, identify_variables

from .nlp import CasadiNLP
from .reformulation import MPECError, MPECReformulation, refuse_untransformed

_UNARY = {
    name: getattr(ca, name)
    for name in [
        "exp",
        "log",
        "log10",
        "sqrt",
        "sin",
        "cos",
        "tan",
        "asin",
        "acos",
        "atan",
        "sinh",
        "cosh",
        "tanh",
        "asinh",
        "acosh",
        "atanh",
        "ceil",
        "floor",
    ]
}


def _sum(node, args):
    return ca.sum1(ca.vertcat(*args)) if len(args) > 8 else sum(args[1:], args[0])


# Checked in order with isinstance: subclasses (Abs before UnaryFunction) come first.
_RULES = [
    (nx.SumExpression, _sum),
    (nx.ProductExpression, lambda n, a: a[0] * a[1]),
    (nx.DivisionExpression, lambda n, a: a[0] / a[1]),
    (nx.PowExpression, lambda n, a: a[0] ** a[1]),
    (nx.NegationExpression, lambda n, a: -a[0]),
    (nx.AbsExpression, lambda n, a: ca.fabs(a[0])),
    (nx.UnaryFunctionExpression, lambda n, a: _unary(n, a[0])),
    (nx.Expr_ifExpression, lambda n, a: ca.if_else(a[0], a[1], a[2])),
    (nx.MaxExpression, lambda n, a: ca.mmax(ca.vertcat(*a))),
    (nx.MinExpression, lambda n, a: ca.mmin(ca.vertcat(*a))),
    (rx.InequalityExpression, lambda n, a: a[0] < a[1] if n.strict else a[0] <= a[1]),
    (rx.EqualityExpression, lambda n, a: a[0] == a[1]),
    (rx.RangedExpression, lambda n, a: ca.logic_and(a[0] <= a[1], a[1] <= a[2])),
]


def _unary(node, arg):
    try:
        return _UNARY[node.getname()](arg)
    except KeyError:
        raise MPECError(f"the SX translator has no rule for function {node.getname()!r}") from None


class _ToSX(StreamBasedExpressionVisitor):
    """Walk a Pyomo expression bottom-up; constants fold to floats, variables to SX symbols."""

    def __init__(self, symbols: dict[int, ca.SX]):
        super().__init__()
        self.symbols = symbols

    def leaf(self, node):
        """The SX (or float) of a non-expression node, or None if it must be descended into."""
        if type(node) in native_numeric_types:
            return float(node)
        if not node.is_potentially_variable():
            return float(pe.value(node))  # Params and variable-free sub-expressions
        if node.is_variable_type():
            return float(node.value) if node.fixed else self.symbols[id(node)]
        return None

    def beforeChild(self, node, child, child_idx):
        value = self.leaf(child)
        return (True, None) if value is None else (False, value)

    def exitNode(self, node, data):
        if node.is_named_expression_type():
            return data[0]
        for cls, rule in _RULES:
            if isinstance(node, cls):
                return rule(node, data)
        raise MPECError(f"the SX translator has no rule for {type(node).__name__}: {node}")

    def translate(self, expr):
        value = self.leaf(expr)
        return ca.SX(value if value is not None else self.walk_expression(expr))


def _rows_and_variables(model: pe.Block):
    """Active rows with at least one finite bound, and the unfixed variables they use."""
    rows = [
        c
        for c in model.component_data_objects(pe.Constraint, active=True, descend_into=True)
        if c.has_lb() or c.has_ub()
    ]
    objectives = list(model.component_data_objects(pe.Objective, active=True, descend_into=True))
    seen: dict[int, object] = {}
    for comp in rows + objectives:
        for var in identify_variables(comp.expr, include_fixed=False):
            seen.setdefault(id(var), var)
    return rows, objectives, list(seen.values())


def _bound(value, default):
    return default if value is None else float(pe.value(value))


def compile_translator(reform: MPECReformulation, eps_written: float) -> CasadiNLP:
    """The clone of ``reform`` (product rows at ``eps_written``) as a CasADi NLP, translated."""
    model = reform.clone
    refuse_untransformed(model)
    rows, objectives, variables = _rows_and_variables(model)
    x = ca.SX.sym("x", len(variables))
    visitor = _ToSX({id(v): x[i] for i, v in enumerate(variables)})
    sense = -1 if objectives and objectives[0].sense == pe.maximize else 1
    f = sense * visitor.translate(objectives[0].expr) if objectives else ca.SX(0)
    g = ca.vertcat(*[visitor.translate(c.body) for c in rows]) if rows else ca.SX(0, 1)
    nlp = CasadiNLP(
        backend="translator",
        x=x,
        f=f,
        g=g,
        lbx=np.array([_bound(v.lb, -np.inf) for v in variables], float),
        ubx=np.array([_bound(v.ub, np.inf) for v in variables], float),
        lbg=np.array([_bound(c.lower, -np.inf) for c in rows], float),
        ubg=np.array([_bound(c.upper, np.inf) for c in rows], float),
        variables=variables,
        constraints=rows,
        sense=sense,
    )
    nlp.locate_product_rows(reform.product_rows, eps_written)
    return nlp
