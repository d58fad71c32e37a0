"""The spec language: pydantic models of a pivoting problem (`Spec`), SI inside.

Field names follow model.md and the paper's symbols where they exist. Defaults are those of
model.md sections 2 and 6; a default that depends on other fields (p_y at start, force limits,
omega_max, eps_max, the last margin knot) is `None` here and filled by `resolve_defaults`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Annotated, Literal

from pydantic import Field, field_validator
from pydantic.fields import FieldInfo

from . import shapes
from ._model import _Model
from .uncertainty import joint_sets, uncertainty_sets
from .units import quantity

SPEC_VERSION = 1


Friction = Annotated[float, Field(ge=0, le=2, description="Coulomb friction coefficient [-]")]


class Contact(_Model):
    """Friction at one contact."""

    mu: Friction


class Contacts(_Model):
    """Friction coefficients of the three contacts (Table I: 0.3, 0.3, 0.8)."""

    wall: Contact = Field(Contact(mu=0.3), description="contact A, upper near corner on the wall: mu_A")
    floor: Contact = Field(Contact(mu=0.3), description="contact B, lower near corner on the floor: mu_B")
    finger: Contact = Field(Contact(mu=0.8), description="contact P, finger on the far face: mu_P")


class Start(_Model):
    """Initial state x_s (model.md 2.3: theta_0 = 0, p_y,0 = w_F/4)."""

    theta: Annotated[float, *quantity("angle", "initial angle theta_0 from flat", ge=0, le=math.pi / 2)] = 0.0
    p_y: (
        Annotated[float, *quantity("length", "initial finger position on the far face, from the p_y origin")] | None
    ) = Field(None, description="default w_F/4 from the p_y origin [m; unit strings accepted]")


class Goal(_Model):
    """Goal state: only theta is constrained (model.md 6 #9)."""

    theta: Annotated[float, *quantity("angle", "final angle theta_N", gt=0, le=math.pi / 2)] = math.pi / 2
    p_y: Annotated[float, *quantity("length", "finger position tracked by Q[1], from the p_y origin")] | None = Field(
        None, description="target of the Q[1] term of (13a); none in the paper [m; unit strings accepted]"
    )


class Cost(_Model):
    """Weights of the benchmark cost (13a) in SI (rad, N): J = sum (x-x_g)'Q(x-x_g) + u'Ru."""

    Q: list[Annotated[float, Field(ge=0)]] = Field(
        [0.1, 0.0], min_length=2, max_length=2, description="diag(Q) for (theta [rad^-2], p_y [m^-2])"
    )
    R: list[Annotated[float, Field(ge=0)]] = Field(
        [0.01, 0.01], min_length=2, max_length=2, description="diag(R) for (f_nP, f_tP) [N^-2]"
    )


class Limits(_Model):
    """Bounds of model.md 2.3; `None` means the documented default."""

    omega_max: Annotated[float, *quantity("angular velocity", "rotation-rate bound", gt=0)] | None = Field(
        None, description="omega_max, default 3 (theta_goal - theta_0) / (N dt) [rad/s]"
    )
    f_P_max: Annotated[float, *quantity("force", "finger force bound", gt=0)] | None = Field(
        None, description="f_P,max, default 10 |mg| [N]"
    )
    f_u: Annotated[float, *quantity("force", "external normal force bound", gt=0)] | None = Field(
        None, description="f_u bound on f_nA, f_nB, default 10 |mg| [N]"
    )


class Execution(_Model):
    """Limits that make a plan executable by a real finger (docs/execution.md); each is off when
    left out, so a spec without them is the paper's problem unchanged."""

    finger_margin: float | None = Field(
        None, ge=0, lt=1, description="m_P: plan the finger's slip law and cone (5) with (1 - m_P) mu_P [-]"
    )
    edge_distance: (
        Annotated[
            float, *quantity("length", "least distance of the finger contact from both edges of the far face", ge=0)
        ]
        | None
    ) = Field(None, description="d: d <= p_y <= w_F - d (e.g. the fingertip's radius) [m; unit strings accepted]")
    slide_rate_max: (
        Annotated[float, *quantity("velocity", "bound on the finger's slide rate along the face", gt=0)] | None
    ) = Field(None, description="p_dot+, p_dot- <= this [m/s; unit strings accepted]")
    force_rate_max: (
        Annotated[float, *quantity("force rate", "bound on the change of each finger force component per second", gt=0)]
        | None
    ) = Field(None, description="|f_nP,k+1 - f_nP,k|, |f_tP,k+1 - f_tP,k| <= dt * this [N/s; unit strings accepted]")
    omega_rate_max: (
        Annotated[float, *quantity("angular acceleration", "bound on the change of the rotation rate per second", gt=0)]
        | None
    ) = Field(
        None, description="|omega_k+1 - omega_k| <= dt * this: no jump onto the goal [rad/s^2; unit strings accepted]"
    )


class Task(_Model):
    """The pivoting task: horizon, time step, boundary states, cost and limits (eq. 13)."""

    horizon: int = Field(60, ge=2, le=2000, description="N: number of intervals (knots 0..N) [-]")
    dt: Annotated[float, *quantity("time", "time step", gt=0)] = 0.1
    start: Start = Start()
    goal: Goal = Goal()
    p_y_origin: Literal["bottom", "top", "centre"] = Field(
        "bottom", description="where p_y = 0 lies on the finger face (model.md 6 #4)"
    )
    finger_pairing: Literal["implicit", "explicit"] = Field(
        "implicit", description="pair interval k's slip rates with the forces of knot k+1 (implicit) or k (explicit)"
    )
    cost: Cost = Cost()
    limits: Limits = Limits()
    execution: Execution = Execution()


class MarginKnots(_Model):
    """The set K of knots where margins are maximised (model.md 3.6 item 6: default 1..N)."""

    first: int = Field(1, ge=0, description="first margin knot [-]")
    last: int | None = Field(None, ge=0, description="last margin knot, default N [-]")


class Joint(_Model):
    """The proportions of a joint box (docs/joint-uncertainty.md): eps in [-k s, k s], z in [-s, s]."""

    eps_per_mm: float | None = Field(
        None,
        gt=0,
        description=(
            "mass+com: the box's eps half-width per mm of its r half-width, default |mg| / c_x (equal fractions of "
            "weight and CoM lever arm) [N/mm]"
        ),
    )
    eps_per_delta: float | None = Field(
        None,
        gt=0,
        description=(
            "mass+friction: the box's eps half-width per unit of its delta_A half-width, default |mg| / mu_A (equal "
            "fractions of weight and wall friction) [N]"
        ),
    )


class Robustness(_Model):
    """What the plan is robust to (eqs. 15-17); `none` is the benchmark TO (13)."""

    uncertainty: str = Field(
        "none",
        description="none: benchmark (13); mass, com: bilevel (17); friction: pivotspec's extension (model.md 4); "
        "[mass, com] or [mass, friction]: a joint box (docs/joint-uncertainty.md); or any kind registered in "
        "pivotspec.spec.uncertainty",
        json_schema_extra=lambda schema: _uncertainty_schema(schema),
    )
    alpha: float = Field(0.001, ge=0, le=1, description="weight of the '-' margin in t+ + alpha t- [-]")
    margin_knots: MarginKnots = MarginKnots()
    eps_max: Annotated[float, *quantity("force", "cap of the mass LPs", gt=0)] | None = Field(
        None, description="eps_max, default |mg| (model.md 3.6) [N]"
    )
    delta_max: float | None = Field(
        None, gt=0, description="cap of the friction LPs on delta_A, default mu_A (model.md 4) [-]"
    )
    reformulation: Literal["kkt", "aligned"] = Field(
        "kkt", description="kkt: each LP by its KKT conditions (16); aligned: feasibility rows only"
    )
    com_bound: Literal["sum", "11b"] = Field(
        "sum",
        description=(
            "(12b) from the sum (11a)+(11b) as printed (needs mu_B < 1), or f_nB from (11b) alone (docs/mechanics.md)"
        ),
    )
    objective: Literal["weighted", "lexicographic"] = Field(
        "weighted",
        description=(
            "weighted: max t+ + alpha t- (the paper's); lexicographic: then max t- with t+ >= primary_fraction x its "
            "optimum (docs/beyond.md)"
        ),
    )
    primary_fraction: float = Field(
        1.0,
        gt=0,
        le=1,
        description="F: the lexicographic second solve holds the '+' margin at >= F x the first solve's [-]",
    )
    joint: Joint = Joint()
    selection: Literal["margins", "effort", "smooth", "none"] = Field(
        "margins",
        description=(
            "which of the plans with the optimal worst-case margins (held to 1e-7) is the plan (docs/selection.md): "
            "margins: every knot's margin raised toward twice the worst case, the lowest most, with 0.1 x (13a); "
            "effort: the least tracking and effort cost (13a); smooth: (13a) plus the changes of the finger force "
            "and rotation rate; none: whichever the solver reaches"
        ),
    )

    @field_validator("uncertainty", mode="before")
    @classmethod
    def _joint_name(cls, value):
        # `[mass, com]` is the joint kind `mass+com` (docs/joint-uncertainty.md)
        if isinstance(value, list) and all(isinstance(v, str) for v in value):
            return joint_name(value)
        return value

    @field_validator("uncertainty")
    @classmethod
    def _registered(cls, value: str) -> str:
        if value not in uncertainty_names() + joint_names():
            names = uncertainty_names()
            boxes = ", ".join(f"[{n.replace('+', ', ')}]" for n in joint_names())
            raise ValueError(
                "expected "
                + ", ".join(f"'{n}'" for n in names[:-1])
                + f" or '{names[-1]}'"
                + (f" (or a joint box: {boxes})" if boxes else "")
            )
        return value


def joint_name(kinds: list[str]) -> str:
    """The registered name of the joint kind over `kinds` (`[com, mass]` -> `mass+com`): the
    kinds in registry order, joined by '+'; names it does not know are kept, in their order, for
    the error message."""
    order = [u.name for u in uncertainty_sets()]
    return "+".join(sorted(kinds, key=lambda k: order.index(k) if k in order else len(order)))


def uncertainty_names() -> list[str]:
    """`none` and every kind in the registry of uncertainty sets (pivotspec.spec.uncertainty)."""
    return ["none", *(u.name for u in uncertainty_sets())]


def joint_names() -> list[str]:
    """Every joint box kind of the registry (`mass+com`, `mass+friction`; docs/joint-uncertainty.md)."""
    return [u.name for u in joint_sets()]


def _uncertainty_schema(schema: dict) -> None:
    # a kind's name, or a joint box as the list of its kinds ([mass, com])
    names, boxes = uncertainty_names() + joint_names(), joint_names()
    schema.pop("type", None)
    parts = {p for n in boxes for p in n.split("+")}
    schema["anyOf"] = [
        {"type": "string", "enum": names},
        {"type": "array", "items": {"type": "string", "enum": sorted(parts)}, "minItems": 2, "maxItems": 2},
    ]


class Output(_Model):
    """Where results go."""

    dir: str = Field("runs", min_length=1, description="parent folder of run directories")


class RangeSweep(_Model):
    """`num` evenly spaced values from `start` to `stop` inclusive (numbers or unit strings)."""

    start: float | str
    stop: float | str
    num: int = Field(ge=2, le=1000)


SweepValues = list | RangeSweep


if TYPE_CHECKING:
    ShapeModel = shapes.Shape
else:  # the registered shapes' models, discriminated on `shape` (rebuilt by `_rebuild_object` on register)
    ShapeModel = shapes.shape_union()


class Spec(_Model):
    """A pivoting problem: object, contacts, task, robustness, solver profile, output."""

    pivotspec: Literal[1] = Field(description="spec language version; must be 1")
    name: str = Field(
        pattern=r"^[A-Za-z0-9][A-Za-z0-9_.=-]*$", max_length=120, description="run name (letters, digits, _ . = -)"
    )
    description: str = Field("", description="free text")
    object: ShapeModel = Field(discriminator="shape", description="the part")
    contacts: Contacts = Contacts()
    gravity: Annotated[float, *quantity("acceleration", "signed gravity g, y up (model.md 1.2)", lt=0)] = -9.81
    task: Task = Task()
    robustness: Robustness = Robustness()
    solver: str = Field("pivoting", pattern=r"^[A-Za-z0-9_-]+$", description="solver profile name in solvers/")
    output: Output = Output()
    sweep: dict[str, SweepValues] | None = Field(
        None, description="field path -> values (list or range); the cartesian product is run by `batch`"
    )

    @property
    def mg(self) -> float:
        """Signed weight m g [N] (negative: y is up)."""
        return self.object.mass * self.gravity


def _rebuild_object() -> None:
    """Make `Spec.object` the union of the shapes registered now (a shape registered after this
    module loaded, e.g. outside the package, becomes a valid `object:`)."""
    Spec.model_fields["object"] = FieldInfo.merge_field_infos(
        Spec.model_fields["object"], annotation=shapes.shape_union()
    )
    Spec.model_rebuild(force=True)


shapes.on_change(_rebuild_object)
