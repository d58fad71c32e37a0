"""The relaxed MPEC as a CasADi NLP, in a backend's own variable and row order.

Both CasADi backends (NL import and SX translator) produce a ``CasadiNLP``; it knows how to move
the product rows to a new eps, how to build a start point from the Pyomo variables, how to load a
solution back (unscaling and back-substituting presolved variables) and how to turn IPOPT's
multipliers into shadow prices of the Pyomo rows.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

import casadi as ca
import numpy as np
import pyomo.core as pe
from pyomo.core.base.constraint import ConstraintData
from pyomo.core.base.var import VarData

#: CasADi's symbolic type of an NLP: SX from the translator, MX from CasADi's own NL reader (nl_backend)
Sym = TypeVar("Sym", bound="ca.SX | ca.MX")


@dataclass
class CasadiNLP(Generic[Sym]):
    """min f(x) s.t. lbg <= g(x) <= ubg, lbx <= x <= ubx, in *backend* (possibly scaled) space.

    ``x_backend = var_scale * x_pyomo``, ``g_backend = con_scale * body_pyomo`` and
    ``f = sense * obj_scale * objective_pyomo`` with sense +1 (min) or -1 (max), because CasADi
    always minimises.
    """

    backend: str
    x: Sym
    f: Sym
    g: Sym
    lbx: np.ndarray
    ubx: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    variables: list[VarData]
    constraints: list[ConstraintData]
    sense: int = 1
    obj_scale: float = 1.0
    var_scale: np.ndarray | None = None
    con_scale: np.ndarray | None = None
    #: (variable, expression) eliminated by a presolve, in evaluation order.
    eliminated: list[tuple[VarData, Any]] = field(default_factory=list)
    #: Indices of the relaxed product rows ``a*b <= eps`` in ``g``.
    product_rows: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    #: The eps the product-row bounds were built with.
    eps_written: float = 0.0

    def __post_init__(self) -> None:
        if self.var_scale is None:
            self.var_scale = np.ones(len(self.variables))
        if self.con_scale is None:
            self.con_scale = np.ones(len(self.constraints))

    def locate_product_rows(self, rows: list[ConstraintData], eps_written: float) -> None:
        """Record where the reformulation's product rows ended up in ``g``."""
        index = {id(c): i for i, c in enumerate(self.constraints)}
        self.product_rows = np.array([index[id(r)] for r in rows if id(r) in index], dtype=int)
        self.eps_written = eps_written

    def row_bounds(self, eps: float) -> tuple[np.ndarray, np.ndarray]:
        """(lbg, ubg) with every product row moved from ``eps_written`` to ``eps``.

        The written bound is ``eps - constant`` in scaled units; shifting by the scaled change keeps
        whatever constant the writer folded in. A negative row scale flips the row, so the shift
        goes to the lower bound then.
        """
        lbg, ubg = self.lbg.copy(), self.ubg.copy()
        rows, con_scale = self.product_rows, self.con_scale
        assert con_scale is not None  # __post_init__ filled it
        shift = (eps - self.eps_written) * con_scale[rows]
        pos = con_scale[rows] > 0
        ubg[rows[pos]] += shift[pos]
        lbg[rows[~pos]] += shift[~pos]
        return lbg, ubg

    def rescale(self, var_step: np.ndarray, row_step: np.ndarray, obj_step: float) -> None:
        """Multiply the scale factors by these steps (positive): the bounds, in backend space, follow."""
        self.var_scale, self.con_scale, self.obj_scale = (
            self.var_scale * var_step,
            self.con_scale * row_step,
            self.obj_scale * obj_step,
        )
        self.lbx, self.ubx = self.lbx * var_step, self.ubx * var_step
        self.lbg, self.ubg = self.lbg * row_step, self.ubg * row_step

    def start_point(self, from_model: bool) -> np.ndarray:
        """x0 in backend space: the variables' current values (or 0), projected onto the bounds."""
        if from_model:
            raw = np.array([v.value if v.value is not None else 0.0 for v in self.variables], float)
        else:
            raw = np.zeros(len(self.variables))
        return np.clip(raw * self.var_scale, self.lbx, self.ubx)

    def load(self, x: np.ndarray) -> None:
        """Write a backend-space point into the Pyomo variables, then the eliminated ones.

        The point is first clipped to the NLP's bounds: IPOPT may end up to its
        ``bound_relax_factor`` outside them, and the presolve's eliminated variables would
        inherit (and amplify) that through their defining expressions.
        """
        x = np.clip(np.asarray(x, float).ravel(), self.lbx, self.ubx)
        for var, val in zip(self.variables, x / self.var_scale):
            var.set_value(float(val), skip_validation=True)
        for var, expr in self.eliminated:
            var.set_value(float(pe.value(expr)), skip_validation=True)

    def shadow_prices(self, lam_g: np.ndarray) -> np.ndarray:
        """d(objective, in its own sense)/d(row bound) for every row, in Pyomo units.

        IPOPT's ``lam_g`` satisfies grad f + J^T lam_g + lam_x = 0 for the minimised f, so
        d f*/d bound = -lam_g; undo the row scaling, the objective scaling and the sign of a max.
        """
        return -np.asarray(lam_g, float).ravel() * self.con_scale / (self.sense * self.obj_scale)
