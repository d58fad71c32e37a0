"""Fingers: a floating fingertip on a gantry, and the torque-controlled KUKA iiwa (`iiwa.py`).

Both take a desired Cartesian force at the fingertip centre (PyBullet world, N) every step; the
force comes from `control.py` (planned feed-forward + impedance + optional force loop).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pivotspec.mechanics import G

from ._quiet import pybullet as p
from .profiles import ReplayProfile
from .scene import COLOURS, Scene, set_contact_dynamics


@dataclass(frozen=True)
class Tip:
    """Fingertip centre position and velocity, PyBullet world [m, m/s]."""

    pos: np.ndarray
    vel: np.ndarray


class FloatingFinger:
    """A sphere on three prismatic axes (x, z, y), so it cannot roll; gravity compensated.

    Only the last axis carries the sphere's collision shape; the finger collides with the part
    only (not with the floor or wall), as a gantry above the scene would.
    """

    kind = "floating"

    def __init__(self, scene: Scene, profile: ReplayProfile, start: np.ndarray):
        bc, m = scene.bc, profile.floating.mass
        self.bc, self.scene = bc, scene
        sphere = bc.createCollisionShape(p.GEOM_SPHERE, radius=profile.fingertip_radius)
        zero, ident = [0, 0, 0], [0, 0, 0, 1]
        self.body = bc.createMultiBody(
            baseMass=0, basePosition=start.tolist(),
            linkMasses=[m, m, m], linkCollisionShapeIndices=[-1, -1, sphere], linkVisualShapeIndices=[-1, -1, -1],
            linkPositions=[zero] * 3, linkOrientations=[ident] * 3, linkInertialFramePositions=[zero] * 3,
            linkInertialFrameOrientations=[ident] * 3, linkParentIndices=[0, 1, 2],
            linkJointTypes=[p.JOINT_PRISMATIC] * 3, linkJointAxis=[[1, 0, 0], [0, 0, 1], [0, 1, 0]])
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

    def tip(self) -> Tip:
        (qx, vx), (qz, vz), (qy, vy) = [s[:2] for s in self.bc.getJointStates(self.body, [0, 1, 2])]
        return Tip(pos=self.start + np.array([qx, qy, qz]), vel=np.array([vx, vy, vz]))

    def apply(self, force: np.ndarray) -> None:
        """Joint forces = the desired tip force (the axes are the world axes) + gravity compensation."""
        self.bc.setJointMotorControlArray(self.body, [0, 1, 2], p.TORQUE_CONTROL,
                                          forces=[float(force[0]), float(force[2]) + self._lift, float(force[1])])

    def displace(self, delta: np.ndarray) -> None:
        """Move the fingertip by `delta` (PyBullet world [m]) at once, keeping its velocity (a scripted push)."""
        for joint, axis in enumerate((0, 2, 1)):  # the axes x, z, y
            q, v = self.bc.getJointState(self.body, joint)[:2]
            self.bc.resetJointState(self.body, joint, q + float(delta[axis]), v)

    def frames(self) -> dict[str, tuple[list[float], list[float]]]:
        """Named link frames for a recording: fingertip only."""
        return {"fingertip": (self.tip().pos.tolist(), [0.0, 0.0, 0.0, 1.0])}
