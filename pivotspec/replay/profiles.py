"""Replay profiles: the controller gains, engine settings and judge thresholds of a replay (YAML).

A profile fixes what a verdict means: the same controller and the same judge for every plan. The
shipped profiles live in `pivotspec/replay/profiles/*.yaml` (package data); `soft`, `default` and
`stiff` differ only in the impedance stiffness of the fingers (the study's stiffness levels).
All numbers are SI (m, N, s, rad) unless the field name says otherwise (`_deg`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ModelWrapValidatorHandler, ValidationError, model_validator
from pydantic_core import PydanticCustomError

from pivotspec.spec import SpecError
from pivotspec.spec.loader import validation_issues
from pivotspec.spec.yamlio import read_yaml

from .fingers import FingerSection, finger, fingers

PROFILES = Path(__file__).resolve().parent / "profiles"


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Engine(_Strict):
    """PyBullet settings (replay-notes: 1 ms steps, cone friction, ERP 0.05, breaking threshold 0.05)."""

    time_step: float = Field(0.001, gt=0, description="simulation step [s]")
    solver_iterations: int = Field(100, ge=1)
    contact_erp: float = Field(0.05, gt=0, le=1)
    contact_breaking_threshold: float = Field(0.05, gt=0, description="[m]")


class Schedule(_Strict):
    """How the plan is followed: feed-forward at the measured angle, impedance target on the plan's timeline."""

    lead_knots: float = Field(
        1.0,
        ge=0,
        description=(
            "the impedance target is the plan at the present time, kept within this many knots of the knot at the "
            "measured angle [-]"
        ),
    )
    cone_fraction: float = Field(
        0.7,
        gt=0,
        le=1,
        description=(
            "the feed-forward's tangential part is kept within this fraction of the plan's friction cone mu_P f_nP"
        ),
    )
    edge_margin: float = Field(
        0.003,
        ge=0,
        description=(
            "the target contact point stays this far inside the far face's edges [m]; a sphere aimed at an edge "
            "rolls over it"
        ),
    )


class ForceLoop(_Strict):
    """PI on the measured in-plane finger force (the paper's F/T sensor), added to the feed-forward."""

    enabled: bool = True
    kp: float = Field(2.0, ge=0, description="proportional gain [-]")
    ki: float = Field(40.0, ge=0, description="integral gain [1/s]")
    cutoff_hz: float = Field(50.0, gt=0, description="low-pass of the measured force [Hz]")
    integrator_cap: float = Field(3.0, ge=0, description="bound of the integral term [N]")


class Judge(_Strict):
    """The verdicts' thresholds: pivoted, as planned, and the reasons of failure (docs/replay.md)."""

    goal_tolerance_deg: float = Field(3.0, gt=0, description="the goal band: theta >= goal - this [deg]")
    hold_time: float = Field(
        0.5, gt=0, description="pivoted: in the goal band, wall and floor contacts kept, this long [s] (settled)"
    )
    contact_distance: float = Field(0.0005, gt=0, description="a contact point counts when closer than this [m]")
    min_loss: float = Field(0.02, gt=0, description="a contact is lost after this long absent [s]")
    filter_tau: float = Field(0.01, gt=0, description="time constant of the contact-force low-pass [s]")
    fall_deg: float = Field(5.0, gt=0, description="fell back: theta this far below its maximum [deg]")
    tumble_deg: float = Field(
        10.0, gt=0, description="tumbled: the pivot axis tilted this far, or theta past goal + this [deg]"
    )
    slip_tolerance: float = Field(
        0.004,
        gt=0,
        description=(
            "finger slipped: p_y this far above or below the controller's reference (the plan's p_y at the measured "
            "angle, edge_margin inside the face) [m]"
        ),
    )
    stall_time: float = Field(
        1.5,
        gt=0,
        description=(
            "stalled: theta gained less than stall_deg in this long more than the plan's own timeline takes to gain "
            "it [s]"
        ),
    )
    stall_deg: float = Field(0.5, gt=0, description="[deg]")
    dropped_window: float = Field(
        0.3, gt=0, description="a fall this soon after the finger is lost counts as dropped [s]"
    )
    time_factor: float = Field(4.0, gt=0, description="time limit = this x the plan's duration + 2 s")
    force_rms_tolerance: float = Field(
        0.15, gt=0, description="finger-force tracking: RMS error / RMS planned force [-]"
    )
    force_peak_tolerance: float = Field(1.5, gt=0, description="finger-force tracking: peak error [N]")
    timeline_tolerance: float = Field(
        0.5,
        gt=0,
        description="as planned: the measured angle at most this far behind or ahead of the plan's own timeline [s]",
    )


class ReplayProfile(_Strict):
    """Everything that fixes a replay's controller and judge, and a section per registered finger
    (`floating:`, `iiwa:`, `panda:`, ...), each validated by its finger's model (`Finger.Section`)."""

    model_config = ConfigDict(extra="allow")  # the finger sections, validated in `_finger_sections`

    name: str = "custom"
    description: str = ""
    engine: Engine = Field(default_factory=Engine)
    fingertip_radius: float = Field(0.004, gt=0, description="spherical fingertip [m]")
    schedule: Schedule = Field(default_factory=Schedule)
    force_loop: ForceLoop = Field(default_factory=ForceLoop)
    judge: Judge = Field(default_factory=Judge)

    @model_validator(mode="wrap")
    @classmethod
    def _finger_sections(cls, data: Any, handler: ModelWrapValidatorHandler[ReplayProfile]) -> ReplayProfile:
        """The settings validated as fields, every other key as the section of the registered finger
        it names (its defaults for a finger not given); all problems reported together."""
        if not isinstance(data, dict):
            return handler(data)
        errors: list[Any] = []
        sections: dict[str, FingerSection] = {}
        for key, value in data.items():
            if key in cls.model_fields:
                continue
            if key not in fingers():
                errors.append(
                    {
                        "type": PydanticCustomError(
                            "unknown_section",
                            "unknown field '{key}'; expected a setting ({settings}) or a registered finger ({names})",
                            {"key": key, "settings": ", ".join(cls.model_fields), "names": ", ".join(fingers())},
                        ),
                        "loc": (key,),
                        "input": value,
                    }
                )
                continue
            try:
                sections[key] = finger(key).Section.model_validate(value)
            except ValidationError as exc:
                errors += [{**e, "loc": (key, *e["loc"])} for e in exc.errors()]
        try:
            profile = handler({k: v for k, v in data.items() if k in cls.model_fields})
        except ValidationError as exc:
            errors = [*exc.errors(), *errors]
        if errors:
            raise ValidationError.from_exception_data(cls.__name__, errors)
        for name in fingers():
            setattr(profile, name, sections.get(name) or finger(name).Section())
        return profile

    def section(self, name: str) -> FingerSection:
        """The finger `name`'s section: the profile's, or its defaults for a finger registered after
        the profile was read; ValueError for an unregistered name."""
        kind = finger(name)
        given = (self.__pydantic_extra__ or {}).get(name)
        if given is None:
            return kind.Section()
        return given if isinstance(given, kind.Section) else kind.Section.model_validate(given)


def profile_names() -> list[str]:
    """The shipped replay profiles."""
    return sorted(p.stem for p in PROFILES.glob("*.yaml"))


def load_replay_profile(name: str | Path = "default") -> ReplayProfile:
    """A shipped profile by name, or a YAML file by path. Raises ValueError with what was expected."""
    path = Path(name)
    if path.suffix not in (".yaml", ".yml"):
        path = PROFILES / f"{name}.yaml"
        if not path.exists():
            raise ValueError(f"no replay profile {str(name)!r} (shipped: {', '.join(profile_names())})")
    # read as a spec is (bounded, no alias bombs): every problem is a SpecError with its line and field
    doc = read_yaml(
        path,
        "replay profile",
        "a mapping of replay settings (engine, schedule, force_loop, judge, ..., and a section per finger: "
        f"{', '.join(fingers())})",
    )
    doc.data.setdefault("name", path.stem)
    try:
        return ReplayProfile.model_validate(doc.data)
    except ValidationError as exc:
        raise SpecError(validation_issues(doc, exc, ReplayProfile)) from None
