"""The registry of uncertainty sets, in the spirit of Pyomo's `TransformationFactory`.

An uncertainty set is one small module that declares everything the stages need to know about
one kind of model error: its margin names, units and labels, its cap and the cap's default, what a
spec planned for it must satisfy, its lower-level LP rows, its closed forms and whether it is
defined for a task. The spec (names, defaults, checks), the compiler (lower levels), the plan
extraction (closed-form margins), the checker (LP re-solves), the CLI tables and the report all
iterate over `uncertainty_sets()`, so a new kind is one new module with `@register` on a subclass of
`UncertaintySet` (docs/architecture.md, "Adding an uncertainty kind").

It lives in the spec, below the model: the spec validates `robustness.uncertainty` and fills the
caps' defaults with it, and the model builds on the spec. It imports only mechanics and numpy at
run time; what a kind reads of a problem is the protocol `ProblemLike`, which `pivotspec.model.Problem`
satisfies.
"""

from __future__ import annotations

from ._base import (
    MarginInfo,
    UncertaintySet,
    joint_set,
    joint_sets,
    margin_sets,
    register,
    uncertainty_set,
    uncertainty_sets,
    unregister,
)

# importing a kind's module registers it; this order is the order of every table
from . import mass  # noqa: F401  isort: skip
from . import com  # noqa: F401  isort: skip
from . import friction  # noqa: F401  isort: skip
from . import joint  # noqa: F401  isort: skip
from .joint import JointSet  # isort: skip  (the joint boxes' base class; after the kinds, whose order is the tables')

__all__ = [
    "JointSet",
    "MarginInfo",
    "UncertaintySet",
    "joint_set",
    "joint_sets",
    "margin_sets",
    "register",
    "uncertainty_set",
    "uncertainty_sets",
    "unregister",
]
