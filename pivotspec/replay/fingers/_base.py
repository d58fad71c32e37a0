"""`Finger`, its profile section, `Tip`, `Stiffness` and the registry itself (no finger is defined here).

A finger is one class: its name, its section of the replay profile (a pydantic model), its
impedance (`stiffness`), how a calibrated stiffness sets its section (`calibration_fields`), its
placement and construction in the scene (`__init__`), its limits (`joint_margins`) and its control
(`apply`). The CLI, the study, the profiles and the calibration iterate `fingers()`, so a new finger
is one module with `@register` on a subclass of `Finger` (docs/replay.md, "Adding a finger").
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

from pivotspec.registry import Registry

if TYPE_CHECKING:  # the profile validates its finger sections with this registry
    from ..profiles import ReplayProfile
    from ..scene import Scene


class FingerSection(BaseModel):
    """A finger's section of the replay profile (`<name>:` in the YAML): its gains and placement."""

    model_config = ConfigDict(extra="forbid")


@dataclass(frozen=True)
class Tip:
    """Fingertip centre position and velocity, PyBullet world [m, m/s]."""

    pos: np.ndarray
    vel: np.ndarray


@dataclass(frozen=True)
class Stiffness:
    """Impedance gains: along / across the planned force in the plane, out of plane [N/m]; damping [N s/m]."""

    along: float
    across: float
    out_of_plane: float
    damping: float
    out_of_plane_damping: float

    def matrix(self, direction: np.ndarray) -> np.ndarray:
        """3 x 3 stiffness with `along` on the in-plane unit `direction` (x, 0, z)."""
        u = direction / max(np.linalg.norm(direction), 1e-12)
        v = np.array([-u[2], 0.0, u[0]])
        y = np.array([0.0, 1.0, 0.0])
        return self.along * np.outer(u, u) + self.across * np.outer(v, v) + self.out_of_plane * np.outer(y, y)


class Finger(ABC):
    """A fingertip in the scene that turns the controller's desired force into actuation.

    Every step the trial reads `tip()`, asks the controller for a force at the fingertip centre
    (PyBullet world, N) and passes it to `apply`. `body` and `link` are the PyBullet body and link
    that touch the part (only they collide with it), `radius` the spherical fingertip's [m].
    """

    name: ClassVar[str]  # `--finger NAME` and the profile's section `NAME:`
    summary: ClassVar[str]  # one phrase for the CLI's help
    Section: ClassVar[type[FingerSection]]  # the profile section's model (its fields and defaults)

    body: int
    link: int
    radius: float

    @abstractmethod
    def __init__(self, scene: Scene, profile: ReplayProfile, start: np.ndarray) -> None:
        """Build the finger in `scene` with its fingertip centre at `start` (PyBullet world [m])."""

    @classmethod
    @abstractmethod
    def stiffness(cls, section: FingerSection) -> Stiffness:
        """The controller's impedance for this finger, from its profile section."""

    @classmethod
    @abstractmethod
    def calibration_fields(cls, stiffness: float, factor: float) -> dict[str, float]:
        """The section's fields set by a calibrated stiffness [N/m] at a profile level of `factor`
        times it (benchmarks/calibrate_replay.py writes them into the shipped profiles)."""

    @abstractmethod
    def tip(self) -> Tip:
        """The fingertip centre's position and velocity now."""

    @abstractmethod
    def apply(self, force: np.ndarray) -> None:
        """Actuate so the fingertip pushes with `force` (PyBullet world [N]) during the next step."""

    def frames(self) -> dict[str, tuple[list[float], list[float]]]:
        """Named link frames (position, quaternion x y z w) for a recording: the fingertip's."""
        return {"fingertip": (self.tip().pos.tolist(), [0.0, 0.0, 0.0, 1.0])}

    def joint_margins(self) -> dict[str, float]:
        """Each joint's smallest distance from its limits so far in the trial [rad or m]; {} for a
        finger without joint limits."""
        return {}


_REGISTRY: Registry[type[Finger]] = Registry("finger", missing=ValueError)


def register(cls: type[Finger]) -> type[Finger]:
    """Class decorator: make the finger `cls.name` known to the replay, the CLI, the study and the
    profiles (a name is registered once)."""
    _REGISTRY.add(cls.name, cls)
    return cls


def unregister(name: str) -> None:
    """Forget the finger `name` (tests that register a finger of their own clean up with it)."""
    _REGISTRY.remove(name)


def fingers() -> tuple[str, ...]:
    """The registered fingers' names, in registration order (floating, iiwa, panda, then any added)."""
    return _REGISTRY.names()


def finger(name: str) -> type[Finger]:
    """The registered finger `name`; ValueError listing the registered ones otherwise."""
    return _REGISTRY.get(name)
