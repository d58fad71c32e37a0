"""MPEC -> relaxed NLP on a clone of the user's model, and the way back.

``MPECReformulation`` is the first compile step: it records every complementarity pair of the
*original* model (certification evaluates those, not the transformed rows), clones the model,
applies ``mpec.simple_nonlinear`` to the clone (products ``<= mpec_bound``) and remembers which
rows of the clone are the relaxed products. After a solve, ``load_back`` copies the clone's values
into the model passed in.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

# pyomo.core, not pyomo.environ: environ imports and loads every Pyomo package's plugins (DAE,
# APPSI, ...; 0.3 s of a compile-solve process, issue 15); mpec.simple_nonlinear is the only plugin
# this engine needs (the NL writer is called directly)
import pyomo.core as pe
import pyomo.mpec.plugins.mpec1  # noqa: F401  registers the transformation "mpec.simple_nonlinear"
from pyomo.core.base.constraint import ConstraintData
from pyomo.core.expr.relational_expr import (
    EqualityExpression,
    InequalityExpression,
    RangedExpression,
)
from pyomo.mpec import Complementarity


class MPECError(ValueError):
    """The model cannot be handed to a backend as it is."""


@dataclass(frozen=True)
class Side:
    """One side of a complementarity pair as ``lower <= body <= upper`` (None = unbounded)."""

    lower: Any
    body: Any
    upper: Any
    is_equality: bool = False

    @property
    def is_free(self) -> bool:
        return self.lower is None and self.upper is None

    @property
    def is_ranged(self) -> bool:
        return self.lower is not None and self.upper is not None and not self.is_equality


@dataclass(frozen=True)
class Pair:
    """A complementarity pair ``first  _|_  second`` of the original model."""

    name: str
    first: Side
    second: Side


def split_side(expr: Any) -> Side:
    """Read a complementarity argument (inequality, ranged, equality or plain expression)."""
    if isinstance(expr, RangedExpression):
        lo, body, up = expr.args
        return Side(lo, body, up)
    if isinstance(expr, InequalityExpression):
        lhs, rhs = expr.args
        # Put the side that holds variables in the body so the slack reads naturally.
        if _is_constant(lhs):
            return Side(lhs, rhs, None)
        if _is_constant(rhs):
            return Side(None, lhs, rhs)
        return Side(0.0, rhs - lhs, None)
    if isinstance(expr, EqualityExpression):
        lhs, rhs = expr.args
        if _is_constant(rhs):
            return Side(rhs, lhs, rhs, is_equality=True)
        return Side(0.0, lhs - rhs, 0.0, is_equality=True)
    return Side(None, expr, None)


def _is_constant(expr: Any) -> bool:
    return not hasattr(expr, "is_potentially_variable") or not expr.is_potentially_variable()


def record_pairs(datas: list) -> list[Pair]:
    """The pairs of complementarity components ``datas`` (``_complementarity_data`` of a model)."""
    return [Pair(data.name, split_side(data._args[0]), split_side(data._args[1])) for data in datas]


def complementarity_pairs(model: pe.Block) -> list[Pair]:
    """The active complementarity pairs of `model`, as its own expressions (nothing transformed)."""
    return record_pairs(_complementarity_data(model))


def _complementarity_data(model: pe.Block) -> list:
    return list(model.component_data_objects(Complementarity, active=True, descend_into=True, sort=True))


def refuse_untransformed(model: pe.Block) -> None:
    """Raise if an active Complementarity would reach a writer (it would silently vanish)."""
    names = [data.name for data in _complementarity_data(model)]
    if names:
        shown = ", ".join(names[:5]) + (", ..." if len(names) > 5 else "")
        raise MPECError(
            f"{len(names)} active untransformed Complementarity component(s) ({shown}): apply "
            "mpec.simple_nonlinear first; writing them would drop the complementarity"
        )


class MPECReformulation:
    """Clone + ``mpec.simple_nonlinear``: the relaxed NLP and the maps back to the original.

    With ``in_place`` the model passed in is transformed itself (no clone: a model built only to
    be solved, as the pipeline's, saves the deep copy, about a quarter of a stage's compile time);
    certification still sees only the user's own rows and variables (``user_rows``, ``user_vars``).

    Attributes
    ----------
    original: the model passed in (left untransformed unless ``in_place``).
    clone: the transformed model handed to a backend (the model itself if ``in_place``); its
        Param ``mpec_bound`` is the eps.
    user_rows, user_vars: the original model's constraints and variables before the transformation.
    pairs: the original complementarity pairs (for certification).
    product_rows: the clone's relaxed product rows ``a*b <= mpec_bound``.
    objective: the clone's active objective (None for a feasibility problem).
    """

    def __init__(self, model: pe.Block, in_place: bool = False):
        self.original = model
        orig_cc = _complementarity_data(model)  # once: a sorted walk of the whole model
        self.pairs = record_pairs(orig_cc)
        self.user_rows = self._datas(pe.Constraint, model)
        self.user_vars = self._datas(pe.Var, model)
        self.clone = model if in_place else model.clone()
        clone_cc = orig_cc if in_place else _complementarity_data(self.clone)
        # clone() preserves component order, so zipping identical structures is exact.
        self._var_map = [] if in_place else list(zip(self._datas(pe.Var, self.clone), self.user_vars))
        clone_rows = self.user_rows if in_place else self._datas(pe.Constraint, self.clone)
        self._con_map = {id(c): o for c, o in zip(clone_rows, self.user_rows)}
        pe.TransformationFactory("mpec.simple_nonlinear").apply_to(self.clone)
        self.product_rows: list[ConstraintData] = []
        for clone_data, orig_data in zip(clone_cc, orig_cc):
            self.product_rows += [
                getattr(clone_data, n) for n in ("ccon", "ccon_l", "ccon_u") if hasattr(clone_data, n)
            ]
            self._seed_aux_var(clone_data, orig_data)
        objectives = list(self.clone.component_data_objects(pe.Objective, active=True, descend_into=True))
        if len(objectives) > 1:
            raise MPECError(f"{len(objectives)} active objectives; an MPEC needs at most one")
        self.objective = objectives[0] if objectives else None

    @staticmethod
    def _datas(ctype, block) -> list:
        return list(block.component_data_objects(ctype, descend_into=True, sort=False))

    @staticmethod
    def _seed_aux_var(clone_data, orig_data) -> None:
        """Start the transformation's auxiliary ``v`` (v = bounded side) at its current value.

        Without this the auxiliary starts at 0 while its defining expression does not, and the
        first stage must first repair that equality.
        """
        if not hasattr(clone_data, "v"):
            return
        side = split_side(orig_data._args[0])
        if side.is_free:  # Pyomo puts the bounded argument first in that case
            side = split_side(orig_data._args[1])
        expr = (
            side.body if side.is_ranged else (side.body - side.lower if side.upper is None else side.upper - side.body)
        )
        val = pe.value(expr, exception=False)
        if val is not None:
            clone_data.v.set_value(val, skip_validation=True)

    def set_eps(self, eps: float) -> None:
        """Set the relaxation parameter of the clone's product rows."""
        self.clone.mpec_bound.set_value(eps)

    def original_constraint(self, clone_con: ConstraintData) -> ConstraintData | None:
        """The user's constraint a clone row came from (None for rows the transformation added)."""
        return self._con_map.get(id(clone_con))

    def load_back(self) -> None:
        """Copy the clone's variable values into the original model's variables (none to copy in place)."""
        for clone_var, orig_var in self._var_map:
            if not orig_var.fixed:
                orig_var.set_value(clone_var.value, skip_validation=True)
