"""A floating fingertip: a sphere on a three-axis gantry (no arm), the reference finger."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from pydantic import Field

from pivotspec.mechanics import G

from .._quiet import pybullet as p
from ..scene import COLOURS, set_contact_dynamics
from ._base import Finger, FingerSection, Stiffness, Tip, register

if TYPE_CHECKING:
    from ..profiles import ReplayProfile
    from ..scene import Scene


class FloatingSection(FingerSection):
    """A fingertip on a three-axis gantry (no arm): planned force feed-forward plus a soft spring."""

    mass: float = Field(0.05, gt=0, description="moving mass of each gantry axis [kg]")
    stiffness: float = Field(30.0, ge=0, description="in-plane spring toward the planned contact point [N/m]")
    damping: float = Field(2.0, ge=0, description="in-plane damping [N s/m]")
    out_of_plane_stiffness: float = Field(300.0, ge=0, description="keeps the finger on the mid-plane [N/m]")
    out_of_plane_damping: float = Field(5.0, ge=0, description="[N s/m]")


@register
class FloatingFinger(Finger):
    """A sphere on three prismatic axes (x, z, y), so it cannot roll; gravity compensated.

    Only the last axis carries the sphere's collision shape; the finger collides with the part
    only (not with the floor or wall), as a gantry above the scene would.
    """

    name = "floating"
    summary = "a fingertip on a gantry"
    Section = FloatingSection

    def __init__(self, scene: Scene, profile: ReplayProfile, start: np.ndarray) -> None:
        cfg = profile.section(self.name)
        assert isinstance(cfg, FloatingSection)  # the profile validated it with `Section`
        bc, m = scene.bc, cfg.mass
        self.bc, self.scene = bc, scene
        sphere = bc.createCollisionShape(p.GEOM_SPHERE, radius=profile.fingertip_radius)
        zero, ident = [0, 0, 0], [0, 0, 0, 1]
        self.body = bc.createMultiBody(
            baseMass=0,
            basePosition=start.tolist(),
            linkMasses=[m, m, m],
            linkCollisionShapeIndices=[-1, -1, sphere],
            linkVisualShapeIndices=[-1, -1, -1],
            linkPositions=[zero] * 3,
            linkOrientations=[ident] * 3,
            linkInertialFramePositions=[zero] * 3,
            linkInertialFrameOrientations=[ident] * 3,
            linkParentIndices=[0, 1, 2],
            linkJointTypes=[p.JOINT_PRISMATIC] * 3,
            linkJointAxis=[[1, 0, 0], [0, 0, 1], [0, 1, 0]],
        )
        self.link = 2
        self.radius = profile.fingertip_radius
        self.start = np.asarray(start, dtype=float)
        for j in range(3):
            set_contact_dynamics(bc, self.body, 1.0, link=j)
        set_contact_dynamics(bc, self.body, scene.true.mu_finger, link=self.link)
        bc.changeVisualShape(self.body, self.link, rgbaColor=COLOURS["finger"])
        bc.setJointMotorControlArray(self.body, [0, 1, 2], p.VELOCITY_CONTROL, forces=[0, 0, 0])
        for other in (scene.floor, scene.wall):
            for link in (-1, 0, 1, 2):
                bc.setCollisionFilterPair(self.body, other, link, -1, 0)
        self._lift = -2 * m * G  # the z axis carries the z and y carriages

    @classmethod
    def stiffness(cls, section: FingerSection) -> Stiffness:
        """Isotropic in the plane (replay-notes: the gantry has no arm to wedge the part)."""
        assert isinstance(section, FloatingSection)
        k = section.stiffness
        return Stiffness(k, k, section.out_of_plane_stiffness, section.damping, section.out_of_plane_damping)

    @classmethod
    def calibration_fields(cls, stiffness: float, factor: float) -> dict[str, float]:
        return {"stiffness": factor * stiffness}

    def tip(self) -> Tip:
        (qx, vx), (qz, vz), (qy, vy) = [s[:2] for s in self.bc.getJointStates(self.body, [0, 1, 2])]
        return Tip(pos=self.start + np.array([qx, qy, qz]), vel=np.array([vx, vy, vz]))

    def apply(self, force: np.ndarray) -> None:
        """Joint forces = the desired tip force (the axes are the world axes) + gravity compensation."""
        self.bc.setJointMotorControlArray(
            self.body,
            [0, 1, 2],
            p.TORQUE_CONTROL,
            forces=[float(force[0]), float(force[2]) + self._lift, float(force[1])],
        )

    def displace(self, delta: np.ndarray) -> None:
        """Move the fingertip by `delta` (PyBullet world [m]) at once, keeping its velocity (a scripted push)."""
        for joint, axis in enumerate((0, 2, 1)):  # the axes x, z, y
            q, v = self.bc.getJointState(self.body, joint)[:2]
            self.bc.resetJointState(self.body, joint, q + float(delta[axis]), v)
