"""`Plan`: a solved pivoting trajectory in SI units, the content of `plan.json` (docs/plan-format.md).

The compiler maps a solved Pyomo model back to a Plan (the inverse of compiling). Margins of
every uncertainty type are computed from the plan's own angles and forces by the closed forms of
`mechanics`, whatever the formulation that produced the plan; the MPEC's own lower-level values
are kept apart under `mpec`.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, SerializeAsAny, ValidationInfo, create_model, field_validator

from pivotspec import mechanics
from pivotspec.spec.uncertainty import margin_sets

from .problem import Problem
from .state import MarginState, margin_state

PLAN_FORMAT = "pivotspec-plan/1"
PLAN_FILE = "plan.json"  # a plan's name in a run directory
KNOT_FIELDS = ("theta", "p_y", "f_nP", "f_tP", "f_nA", "f_nB", "f_tA", "f_tB")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Knots(_Strict):
    """Per-knot arrays k = 0..N. Angles in rad, p_y in m from the far face's bottom edge, forces in N,
    world positions [x, y] in m (origin at the wall/floor corner, y up)."""

    t: list[float] = Field(description="time of each knot [s]")
    theta: list[float]
    p_y: list[float]
    f_nP: list[float]
    f_tP: list[float]
    f_nA: list[float]
    f_nB: list[float]
    f_tA: list[float] = Field(description="wall friction, mu_A f_nA by the slipping law (4) [N]")
    f_tB: list[float] = Field(description="floor friction, -mu_B f_nB by the slipping law (4) [N]")
    A: list[tuple[float, float]]
    B: list[tuple[float, float]]
    C: list[tuple[float, float]]
    P: list[tuple[float, float]]

    def margin_state(self, prob: Problem) -> MarginState:
        """This trajectory at the margin knots K of `prob` (`model.state.margin_state`)."""
        return margin_state(prob, self.theta, self.p_y, self.f_nP, self.f_tP)


class Intervals(_Strict):
    """Per-interval rates k = 0..N-1: rotation [rad/s] and finger slip [m/s]."""

    omega: list[float]
    p_dot_plus: list[float]
    p_dot_minus: list[float]


class Worst(_Strict):
    """A worst case over K: its value (null if some LP is infeasible), the knot where it occurs, and
    whether the LP's cap (not a contact) sets it there: a capped margin is a bound, not a measurement."""

    value: float | None
    knot: int | None
    capped: bool = False


class Margins(BaseModel):
    """Closed-form margins on K (model.md 3.3, 4), SI: eps in N, r in m, delta unitless; one list per
    margin field, in the order of `knots`; null marks an infeasible lower level (a lost contact at
    the nominal point), never 0.

    Its fields come from the registry (`margins_model`): every LP kind's two fields, in registry
    order, and a joint box's two when the plan was made for it. This class holds what every plan's
    margins share; the annotations below are for the type checker only (the fields' order in
    plan.json is the registry's, see `_COMMON`).
    """

    model_config = ConfigDict(extra="forbid")

    if TYPE_CHECKING:
        knots: list[int]
        finger_margin: list[float | None]
        eps_cap_active: list[bool]
        capped: dict[str, list[bool]]
        worst: dict[str, Worst]

    def of(self, field: str) -> list[float | None]:
        """The per-knot values of margin `field` (e.g. "eps_plus")."""
        return getattr(self, field)

    def __reduce__(self) -> tuple[Any, ...]:
        # a registry-built model is no module attribute pickle could find (a multi-start's processes
        # send plans back): pickle its registry key and pydantic's own state, and rebuild the model
        return (_unpickle_margins, (_KINDS[type(self)], self.__getstate__()))


#: the fields every plan's margins have beside the kinds', after the LP kinds' (as plan.json lists them)
_COMMON: dict[str, Any] = {
    "finger_margin": (
        list[float | None],
        Field(
            default_factory=list,
            description="1 - |f_tP| / (mu_P f_nP): tolerable relative decrease of the finger friction [-]",
        ),
    ),
    "eps_cap_active": (list[bool], Field(description="the eps_max row sets eps+ or eps- (model.md 3.6 item 1)")),
    "capped": (
        dict[str, list[bool]],
        Field(default_factory=dict, description="margin field -> the cap row sets it, per knot"),
    ),
    "worst": (dict[str, Worst], ...),
}


def margins_model(uncertainty: str = "none") -> type[Margins]:
    """The `Margins` of a plan for `uncertainty` with the registry in force: `knots`, every LP
    kind's two fields, `_COMMON`, then its own joint box's two fields (a plan of another kind has none)."""
    kinds = tuple((u.lower_level, tuple(m.field for m in u.margins)) for u in margin_sets(uncertainty))
    return _margins_model(kinds)


@functools.cache
def _margins_model(kinds: tuple[tuple[str, tuple[str, ...]], ...]) -> type[Margins]:
    # one model per registry state and joint box: registering a kind (a test's) makes a new one
    per_knot: Any = (list[float | None], ...)
    lp: dict[str, Any] = {f: per_knot for level, fields in kinds if level == "lp" for f in fields}
    box: dict[str, Any] = {f: per_knot for level, fields in kinds if level != "lp" for f in fields}
    model = create_model("Margins", __base__=Margins, knots=(list[int], ...), **lp, **_COMMON, **box)
    _KINDS[model] = kinds
    return model


#: each registry-built Margins model -> the key `_margins_model` built it from
_KINDS: dict[type[Margins], tuple[tuple[str, tuple[str, ...]], ...]] = {}


def _unpickle_margins(kinds: tuple[tuple[str, tuple[str, ...]], ...], state: dict[str, Any]) -> Margins:
    """A pickled `Margins` (`Margins.__reduce__`) back, in the model of its registry key."""
    margins = _margins_model(kinds).__new__(_margins_model(kinds))
    margins.__setstate__(state)
    return margins


class StartOutcome(_Strict):
    """What one start of a multi-start solve gave (`pivotspec.pipeline.multistart`): its solve's
    status and message, its MPEC objective, the score the starts are ranked by (t+ + alpha t- of
    the planned kind from the closed-form margins, or minus the benchmark's cost; null when not
    certified), the worst closed-form margins (SI), IPOPT iterations, wall time [s] and whether
    its plan is the one kept."""

    start: str
    status: str
    message: str = ""
    objective: float | None = None
    score: float | None = None
    margins: dict[str, float | None] = Field(default_factory=dict)
    iterations: int = 0
    time: float = 0.0
    kept: bool = False


class Selection(_Strict):
    """Which of the plans with the optimal worst case this plan is (docs/selection.md).

    `rule` the spec's `robustness.selection`; `primary` the worst-case margins t+*, t-* the primary
    solve reached and `held` what the selection problem held them at ((1 - slack) t*), by side
    ("plus", "minus") in the planned kind's SI unit; `value` the rule's criterion at this plan (SI,
    dimensionless as Q and R make (13a)); `status`, `message` the selection solve's outcome
    (a failed one leaves the primary plan in place, and the certificate says it is no canonical plan).
    """

    rule: str
    slack: float
    primary: dict[str, float]
    held: dict[str, float]
    value: float | None = None
    status: str
    message: str = ""


class Plan(_Strict):
    """A plan: status, the resolved spec, trajectory, margins, solver record and versions."""

    format: str = PLAN_FORMAT
    status: str = Field(description="optimal (certified by the solver stage), infeasible, failed or time_limit")
    message: str = ""
    spec: dict
    knots: Knots
    intervals: Intervals
    margins: SerializeAsAny[Margins]  # of `margins_model(its uncertainty)`: serialised with its own fields
    mpec: dict = Field(default_factory=dict, description="the MPEC's own t+, t-, lower-level values")
    solver: dict = Field(default_factory=dict)
    versions: dict = Field(default_factory=dict)
    starts: list[StartOutcome] | None = Field(
        None, description="every start's outcome of a multi-start solve; absent otherwise"
    )
    selection: Selection | None = Field(
        None,
        description="the selection among the optimal plans (docs/selection.md); absent for a plan made without one",
    )

    @field_validator("margins", mode="before")
    @classmethod
    def _registered_margins(cls, value: Any, info: ValidationInfo) -> Any:
        # the margins' fields depend on the plan's kind: read it from the resolved spec validated before them
        if not isinstance(value, dict):
            return value
        robustness = info.data.get("spec", {}).get("robustness", {})
        uncertainty = robustness.get("uncertainty", "none") if isinstance(robustness, dict) else "none"
        return margins_model(uncertainty if isinstance(uncertainty, str) else "none").model_validate(value, strict=True)

    def digest(self) -> str:
        """sha256 of the plan's canonical JSON (keys sorted, no spaces), what a certificate names as
        the plan it checked: a file's formatting and key order do not change it, an edited number does."""
        canonical = json.dumps(self.model_dump(mode="json"), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(canonical.encode()).hexdigest()


def _clean(values) -> list[float | None]:
    """Floats for JSON: nan (infeasible LP) becomes None; inf cannot occur with the caps."""
    return [None if not math.isfinite(v) else float(v) for v in np.asarray(values, dtype=float)]


def _worst(values: list[float | None], knots: list[int], capped: list[bool]) -> Worst:
    if not values or any(v is None for v in values):
        bad = next((k for k, v in zip(knots, values) if v is None), None)
        return Worst(value=None, knot=bad)
    i = int(np.argmin(np.asarray(values, dtype=float)))
    return Worst(value=values[i], knot=knots[i], capped=capped[i])


def closed_form_margins(prob: Problem, knots: Knots) -> Margins:
    """Margins of every registered kind at the knots of K from the plan's own angles, positions and forces."""
    state = knots.margin_state(prob)
    K, pos, f_x, f_y = state.K, state.pos, state.f_x, state.f_y
    values, capped = {}, {}
    for u in margin_sets(prob.uncertainty):  # every LP kind, and a joint box planned for
        fields = [m.field for m in u.margins]
        if u.undefined(prob):  # no LP exists for this task: null, like an infeasible one
            pair, caps = (np.full(len(K), np.nan),) * 2, (np.zeros(len(K), dtype=bool),) * 2
        else:
            pair, caps = u.closed_forms(prob, pos, f_x, f_y), u.capped(prob, pos, f_x, f_y)
        for field, v, c in zip(fields, pair, caps):
            values[field] = _clean(np.atleast_1d(v))
            capped[field] = [bool(x) for x in np.broadcast_to(c, (len(K),))]
    worst = {field: _worst(v, K, capped[field]) for field, v in values.items()}
    # the finger's own margin with the real mu_P (docs/execution.md E6); no cap: never capped
    finger = _clean(np.atleast_1d(mechanics.finger_margin(state.f_nP, state.f_tP, prob.mu_P)))
    worst["finger_margin"] = _worst(finger, K, [False] * len(K))
    cap = np.array(capped["eps_plus"]) | np.array(capped["eps_minus"])
    return margins_model(prob.uncertainty)(
        knots=K, **values, finger_margin=finger, eps_cap_active=[bool(c) for c in cap], capped=capped, worst=worst
    )


def knots_from_arrays(prob: Problem, values: dict[str, np.ndarray]) -> Knots:
    """Per-knot record from trajectory arrays: frictions by the slipping law, world positions by FK."""
    theta, p_y = np.asarray(values["theta"], dtype=float), np.asarray(values["p_y"], dtype=float)
    world = mechanics.world_positions(prob.geom, theta, p_y)

    def points(xy):
        return [
            (float(x), float(y))
            for x, y in zip(np.broadcast_to(xy[0], theta.shape), np.broadcast_to(xy[1], theta.shape))
        ]

    return Knots(
        t=[k * prob.dt for k in prob.knots],
        theta=theta.tolist(),
        p_y=p_y.tolist(),
        f_nP=values["f_nP"].tolist(),
        f_tP=values["f_tP"].tolist(),
        f_nA=values["f_nA"].tolist(),
        f_nB=values["f_nB"].tolist(),
        f_tA=(prob.mu_A * values["f_nA"]).tolist(),  # eq. (4): A slides down, friction up
        f_tB=(-prob.mu_B * values["f_nB"]).tolist(),  # eq. (4): B slides away, friction toward the wall
        A=points(world.A),
        B=points(world.B),
        C=points(world.C),
        P=points(world.P),
    )
