"""Replay profiles: the controller gains, engine settings and judge thresholds of a replay (YAML).

A profile fixes what a verdict means: the same controller and the same judge for every plan. The
shipped profiles live in `pivotspec/replay/profiles/*.yaml` (package data); `soft`, `default` and
`stiff` differ only in the impedance stiffness of the fingers (the study's stiffness levels).
All numbers are SI (m, N, s, rad) unless the field name says otherwise (`_deg`).
"""

from __future__ import annotations

from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from pivotspec.spec import SpecError
from pivotspec.spec.loader import validation_issues
from pivotspec.spec.yamlio import read_yaml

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
    """How the plan is followed: by the measured angle, with the impedance target a little ahead."""

    lead_deg: float = Field(5.0, ge=0, description="the impedance target is the plan at theta + lead [deg]")
    cone_fraction: float = Field(0.7, gt=0, le=1, description="the feed-forward's tangential part is kept within this fraction of the plan's friction cone mu_P f_nP")
    edge_margin: float = Field(0.003, ge=0, description="the target contact point stays this far inside the far face's edges [m]; a sphere aimed at an edge rolls over it")


class Floating(_Strict):
    """A fingertip on a three-axis gantry (no arm): planned force feed-forward plus a soft spring."""

    mass: float = Field(0.05, gt=0, description="moving mass of each gantry axis [kg]")
    stiffness: float = Field(30.0, ge=0, description="in-plane spring toward the planned contact point [N/m]")
    damping: float = Field(2.0, ge=0, description="in-plane damping [N s/m]")
    out_of_plane_stiffness: float = Field(300.0, ge=0, description="keeps the finger on the mid-plane [N/m]")
    out_of_plane_damping: float = Field(5.0, ge=0, description="[N s/m]")


class Iiwa(_Strict):
    """The torque-controlled KUKA iiwa: Cartesian impedance at the fingertip + planned force feed-forward.

    The stiffness may differ along the planned force and across it (replay-notes); the reference
    uses 30 N/m both ways, since 300 N/m along it pressed about three times the planned force.
    The base sits `base_x` from the wall: every joint stays 0.67 rad or more from its limits
    through the whole pivot of gear 1.
    """

    base_x: float = Field(0.85, gt=0, description="base distance from the wall along x [m]")
    stiffness_along: float = Field(30.0, ge=0, description="along the planned finger force [N/m]")
    stiffness_across: float = Field(30.0, ge=0, description="across it, in the plane [N/m]")
    stiffness_out_of_plane: float = Field(300.0, ge=0, description="[N/m]")
    damping: float = Field(10.0, ge=0, description="Cartesian damping [N s/m]")
    orientation_stiffness: float = Field(2.0, ge=0, description="[N m/rad]")
    orientation_damping: float = Field(0.2, ge=0, description="[N m s/rad]; 2 was unstable at 1 ms")
    posture_stiffness: float = Field(2.0, ge=0, description="null-space pull to the start posture [N m/rad]")
    posture_damping: float = Field(0.3, ge=0, description="null-space joint damping [N m s/rad]")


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
    hold_time: float = Field(0.5, gt=0, description="pivoted: in the goal band, wall and floor contacts kept, this long [s] (settled)")
    contact_distance: float = Field(0.0005, gt=0, description="a contact point counts when closer than this [m]")
    min_loss: float = Field(0.02, gt=0, description="a contact is lost after this long absent [s]")
    filter_tau: float = Field(0.01, gt=0, description="time constant of the contact-force low-pass [s]")
    fall_deg: float = Field(5.0, gt=0, description="fell back: theta this far below its maximum [deg]")
    tumble_deg: float = Field(10.0, gt=0, description="tumbled: the pivot axis tilted this far, or theta past goal + this [deg]")
    slip_tolerance: float = Field(0.004, gt=0, description="finger slipped: p_y this far above or below the controller's reference (the plan's p_y at the measured angle, edge_margin inside the face) [m]")
    stall_time: float = Field(1.5, gt=0, description="stalled: theta gained less than stall_deg in this long more than the plan's own timeline takes to gain it [s]")
    stall_deg: float = Field(0.5, gt=0, description="[deg]")
    dropped_window: float = Field(0.3, gt=0, description="a fall this soon after the finger is lost counts as dropped [s]")
    time_factor: float = Field(4.0, gt=0, description="time limit = this x the plan's duration + 2 s")
    force_rms_tolerance: float = Field(0.15, gt=0, description="finger-force tracking: RMS error / RMS planned force [-]")
    force_peak_tolerance: float = Field(1.5, gt=0, description="finger-force tracking: peak error [N]")
    timeline_tolerance: float = Field(0.5, gt=0, description="as planned: the measured angle at most this far behind or ahead of the plan's own timeline [s]")


class ReplayProfile(_Strict):
    """Everything that fixes a replay's controller and judge."""

    name: str = "custom"
    description: str = ""
    engine: Engine = Field(default_factory=Engine)
    fingertip_radius: float = Field(0.004, gt=0, description="spherical fingertip [m]")
    schedule: Schedule = Field(default_factory=Schedule)
    floating: Floating = Field(default_factory=Floating)
    iiwa: Iiwa = Field(default_factory=Iiwa)
    force_loop: ForceLoop = Field(default_factory=ForceLoop)
    judge: Judge = Field(default_factory=Judge)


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
    doc = read_yaml(path, "replay profile", "a mapping of replay settings (engine, floating, iiwa, force_loop, judge, ...)")
    doc.data.setdefault("name", path.stem)
    try:
        return ReplayProfile.model_validate(doc.data)
    except ValidationError as exc:
        raise SpecError(validation_issues(doc, exc, ReplayProfile)) from None
