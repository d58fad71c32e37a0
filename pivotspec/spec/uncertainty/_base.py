"""`UncertaintySet`, `MarginInfo` and the registry itself (no kind is defined here)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar, Protocol

import numpy as np

from pivotspec import mechanics
from pivotspec.registry import Registry

if TYPE_CHECKING:  # the spec's own modules, for annotations only: models.py and physical.py import the registry
    from ..models import Spec
    from ..physical import Issue
    from .joint import JointSet


class ProblemLike(Protocol):
    """What a kind reads of a problem: `pivotspec.model.Problem` (and the compiler's view of it)
    satisfies it. The registry sits below the model (the spec validates kind names with it), so
    it names the attributes it needs instead of importing the model."""

    @property
    def geom(self) -> mechanics.Geometry: ...  # the part's side view (body frame, m)
    @property
    def mu_A(self) -> Any: ...  # wall friction [-] (a number, or the compiler's data variable)
    @property
    def mu_B(self) -> Any: ...  # floor friction [-]
    @property
    def mg(self) -> Any: ...  # signed weight m g [N], < 0
    @property
    def com_variant(self) -> str: ...  # "sum" (12b as printed) or "11b"
    @property
    def caps(self) -> Mapping[str, Any]: ...  # LP kind -> its cap (si_unit), None for no cap row
    @property
    def ratios(self) -> Mapping[str, float]: ...  # joint box -> its eps half-width per unit of z [N / si_unit]


@dataclass(frozen=True)
class MarginInfo:
    """One margin of a kind as tables and figures show it.

    `field` names it in plan.json (`margins.<field>`, SI); `label` is the column header ("eps+*");
    `unit` the display unit and `factor` the multiplier from SI to it; `meaning` one phrase.
    """

    field: str
    label: str
    unit: str
    factor: float
    meaning: str


class UncertaintySet:
    """One kind of model error and its one-dimensional lower-level LPs (model.md 3.3, 4).

    Each margin knot k has a "+" and a "-" LP `max y s.t. a_j y <= b_j`; y >= 0 is its last row.
    Subclasses set the class attributes and implement `rows` and `closed_forms`.
    """

    name: ClassVar[str]  # the spec's `robustness.uncertainty` value
    si_unit: ClassVar[str]  # unit of y in plan.json: "N", "m" or "1"
    tolerance: ClassVar[float]  # agreement required between two solutions of one LP, in si_unit
    tolerance_source: ClassVar[str]  # where that tolerance comes from
    margins: ClassVar[tuple[MarginInfo, MarginInfo]]  # ("+" margin, "-" margin)
    cap_field: ClassVar[str | None] = None  # the `robustness` field holding the cap; its default is `default_cap`
    extension: ClassVar[bool] = False  # pivotspec's own kind, not the paper's
    # "lp": one-dimensional "+" and "-" LPs (`rows`), the margins every plan carries; "vertex": a joint
    # box of size s held by vertex conditions (`vertex_conditions`, docs/joint-uncertainty.md)
    lower_level: ClassVar[str] = "lp"

    def default_cap(self, spec: Spec) -> float:
        """The cap (si_unit) when the spec leaves `robustness.<cap_field>` out; a kind with a
        `cap_field` defines it (`spec.with_defaults` fills the field with it)."""
        raise NotImplementedError

    def spec_issues(self, spec: Spec) -> list[Issue]:
        """What a spec planned for this kind needs beyond its fields (checked on the spec with its
        defaults filled): (field path, what was expected, the bad value) per problem."""
        return []

    def cap(self, prob: ProblemLike) -> Any:
        """The cap row y <= cap of both LPs (unit si_unit), or None for no cap row."""
        return prob.caps[self.name]

    def undefined(self, prob: ProblemLike) -> str | None:
        """Why this kind has no LP for `prob` (a sentence), or None when it is defined."""
        return None

    def scale(self, prob: ProblemLike) -> float:
        """A typical size of the margins for `prob` (si_unit): the compiler scales the MPEC by it."""
        raise NotImplementedError

    def rows(self, prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any) -> mechanics.MarginLP:
        """Both LPs at positions `pos` (m, relative to B) and world finger force (f_x, f_y) (N).

        Evaluates on floats, numpy arrays and Pyomo expressions (the compiler's KKT rows, eq. 16)."""
        raise NotImplementedError

    def closed_forms(self, prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any) -> tuple[Any, Any]:
        """The two LP optima (y+*, y-*) in si_unit, float/numpy: nan infeasible, inf unbounded."""
        lp = self.rows(prob, pos, f_x, f_y)
        return mechanics.lp1d_max(lp.plus), mechanics.lp1d_max(lp.minus)

    def vertex_conditions(
        self, prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any, s: Any
    ) -> list[tuple[str, Any]]:
        """A "vertex" kind only: (name, g) pairs, g >= 0 for every pair iff the box of size s is tolerated
        (floats, numpy or Pyomo expressions, like `rows`)."""
        raise NotImplementedError

    def capped(self, prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any) -> tuple[np.ndarray, np.ndarray]:
        """Where the cap row sets the "+" and the "-" optimum (model.md 3.6 item 1 asks to report it)."""
        lp = self.rows(prob, pos, f_x, f_y)
        return np.atleast_1d(mechanics.cap_active(lp.plus)), np.atleast_1d(mechanics.cap_active(lp.minus))


_REGISTRY: Registry[UncertaintySet] = Registry("uncertainty kind")


def register(cls: type[UncertaintySet]) -> type[UncertaintySet]:
    """Class decorator: make the kind `cls.name` known to every stage (a name is registered once)."""
    if cls.name == "none":  # the benchmark's name, which is no kind
        raise ValueError(f"uncertainty kind {cls.name!r} is already registered")
    _REGISTRY.add(cls.name, cls())
    return cls


def unregister(name: str) -> None:
    """Forget the kind `name` (tests that register a kind of their own clean up with it)."""
    _REGISTRY.remove(name)


def uncertainty_sets() -> tuple[UncertaintySet, ...]:
    """Every registered kind with "+" and "-" LPs, in registration order (mass, com, friction, then
    any added): the margins every plan carries, whatever its formulation."""
    return tuple(u for u in _REGISTRY.entries() if u.lower_level == "lp")


def joint_sets() -> tuple[JointSet, ...]:
    """Every registered "vertex" kind (a joint box: mass+com, mass+friction); a plan carries its
    margins only when it was planned for it (`margin_sets`)."""
    from .joint import JointSet  # the boxes' base class builds on this module

    return tuple(u for u in _REGISTRY.entries() if isinstance(u, JointSet))


def joint_set(name: str) -> JointSet:
    """The registered joint box `name`; KeyError naming the registered boxes otherwise."""
    boxes = {u.name: u for u in joint_sets()}
    if name not in boxes:
        raise KeyError(f"no joint box {name!r}; registered: {', '.join(boxes)}")
    return boxes[name]


def margin_sets(uncertainty: str) -> tuple[UncertaintySet, ...]:
    """The kinds whose margins a plan for `uncertainty` carries: every LP kind, and its own joint box."""
    own = tuple(u for u in joint_sets() if u.name == uncertainty)
    return uncertainty_sets() + own


def uncertainty_set(name: str) -> UncertaintySet:
    """The registered kind `name`; KeyError naming the known ones otherwise."""
    return _REGISTRY.get(name)
