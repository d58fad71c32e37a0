"""The physical data of a compiled problem as variables, so that one compiled NLP serves other data.

A fresh compile bakes every number of the `Problem` into the model (the NL file holds them as
constants). A `Planner` (pivotspec.pipeline) compiles instead with `DataView`: the weight mg, the
three frictions and the finite caps of the LPs are Pyomo variables of the model (`m.data`), the
start state is not fixed, and the NL file keeps them as variables. The engine then pins each to its
value through its bounds (lb = ub; IPOPT's `fixed_variable_treatment make_parameter` takes them out
of the iteration), so a new mass, friction or start state is new bounds, not a new model
(docs/mpc.md). Everything else about the problem is its structure (`structure`).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, cast

import pyomo.core as pyo

from pivotspec import mechanics
from pivotspec.model import Problem, uncertainty_set

#: the Problem's scalar data fields that a compiled model reads as variables: signed weight m g [N],
#: wall, floor and finger friction [-]
SCALARS = ("mg", "mu_A", "mu_B", "mu_P")
#: data the compiled model holds only as variable bounds (eq. 13 bounds, the start state)
BOUND_FIELDS = ("f_P_max", "f_u", "omega_max", "theta_start", "p_y_start")


def finite_caps(prob: Problem) -> dict[str, float]:
    """The LP caps that are numbers (the kinds' `cap_field`s): data; a missing or infinite cap is structure."""
    return {k: float(v) for k, v in prob.caps.items() if v is not None and math.isfinite(v)}


def data_values(prob: Problem) -> dict[str, float]:
    """Every data variable's value for `prob`, by its index in `m.data`."""
    return {
        **{name: float(getattr(prob, name)) for name in SCALARS},
        **{f"cap_{k}": v for k, v in finite_caps(prob).items()},
    }


def structure(prob: Problem) -> tuple:
    """What a compiled model of `prob` cannot change by data: the Problem with its data blanked.
    Two problems with equal structures share one compiled NLP."""
    blank: dict[str, Any] = {name: 0.0 for name in SCALARS + BOUND_FIELDS}  # Problem fields, the values replace() sets
    caps: dict[str, Any] = {
        k: ("data" if k in finite_caps(prob) else v) for k, v in prob.caps.items()
    }  # a data cap: a marker
    if prob.uncertainty == "none" or uncertainty_set(prob.uncertainty).lower_level == "lp":
        blank["ratios"] = {}  # the joint boxes' proportions (defaults from mg): no LP kind reads them
    return tuple(
        sorted(
            (f.name, repr(v))
            for f, v in zip(
                dataclasses.fields(prob), dataclasses.astuple(dataclasses.replace(prob, name="", caps=caps, **blank))
            )
        )
    )


class DataView:
    """`prob` as the compiler reads it, its data (`SCALARS`, finite caps) as the variables `data`
    (unbounded, at their values: the engine pins them), which `build_trajectory` adds to the model as
    `m.data`. Every other attribute is the Problem's own."""

    def __init__(self, prob: Problem, extra: dict[str, float] | None = None):
        self.problem = prob
        self.add_data(extra or {})

    def add_data(self, extra: dict[str, float]) -> None:
        """Data beyond the Problem's (a stage's own, e.g. the selection's t_held), before compiling."""
        values = {**data_values(self.problem), **extra}
        self.data = pyo.Var(
            list(values), initialize=values, doc="data held by bounds: mg [N], frictions [-], caps, a stage's own"
        )
        self.data.construct()  # its entries are read before build_trajectory attaches it
        self.caps = {k: (self.data[f"cap_{k}"] if f"cap_{k}" in values else v) for k, v in self.problem.caps.items()}

    def __getattr__(self, name: str):
        if name in SCALARS:
            return self.data[name]
        return getattr(self.problem, name)

    @property
    def mu_P_plan(self):
        """(1 - m_P) mu_P as an expression of the data (docs/execution.md, E1)."""
        return mechanics.planned_finger_mu(self.data["mu_P"], self.problem.finger_margin)


def as_problem(prob: Problem | DataView) -> Problem:
    """`prob` typed as what the compiler's functions read: a DataView answers every attribute of its
    Problem (`__getattr__`), the data as Pyomo variables where the Problem has numbers."""
    return cast(Problem, prob)


def numbers(prob: Problem | DataView) -> Problem:
    """The numeric Problem behind `prob` (a `DataView` or a Problem): for what must stay a number
    (scaling factors, start points, which rows exist)."""
    return prob.problem if isinstance(prob, DataView) else prob
