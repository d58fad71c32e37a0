"""A torque-controlled arm from `pybullet_data` with a spherical fingertip: what the iiwa and the
Panda share (`iiwa.py`, `panda.py` say which robot, where its fingertip sits and where it stands).

Every step: tau = ID(q, qdot, 0) (gravity and Coriolis, `calculateInverseDynamics`)
             + J_v^T f (the controller's fingertip force: planned feed-forward + impedance)
             + J_w^T (orientation stiffness and damping) + a null-space posture term,
with J from `calculateJacobian` at the fingertip link's origin (the sphere centre). Joint values go
to PyBullet as Python lists (numpy arrays crash both calls in pybullet 3.2.7). The fingertip is a
fixed link added to a copy of the URDF (written atomically) without the links' visuals and
collisions; only the fingertip collides, with the part only: the arm's links pass through the
floor and wall.
"""

from __future__ import annotations

import math
import os
import re
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, ClassVar

import numpy as np
from pydantic import Field

from .._quiet import pybullet as p
from ..scene import COLOURS, set_contact_dynamics
from ._base import Finger, FingerSection, Stiffness, Tip

if TYPE_CHECKING:
    from ..profiles import ReplayProfile
    from ..scene import Scene


class ArmSection(FingerSection):
    """A torque-controlled arm: Cartesian impedance at the fingertip + planned force feed-forward.

    The stiffness may differ along the planned force and across it (replay-notes). The base sits
    `base_x` from the wall on the floor; each arm's subclass sets its default.
    """

    base_x: float = Field(gt=0, description="base distance from the wall along x [m] (each arm's own default)")
    stiffness_along: float = Field(30.0, ge=0, description="along the planned finger force [N/m]")
    stiffness_across: float = Field(30.0, ge=0, description="across it, in the plane [N/m]")
    stiffness_out_of_plane: float = Field(300.0, ge=0, description="[N/m]")
    damping: float = Field(10.0, ge=0, description="Cartesian damping [N s/m]")
    inner_damping: float = Field(
        0.0,
        ge=0,
        description="the arm's own Cartesian damping at the fingertip, below the "
        "force loop (as a robot's own impedance loop): the loop corrects it in contact [N s/m]",
    )
    orientation_stiffness: float = Field(2.0, ge=0, description="[N m/rad]")
    orientation_damping: float = Field(0.2, ge=0, description="[N m s/rad]; 2 was unstable at 1 ms")
    posture_stiffness: float = Field(2.0, ge=0, description="null-space pull to the start posture [N m/rad]")
    posture_damping: float = Field(0.3, ge=0, description="null-space joint damping [N m s/rad]")


def write_urdf(text: str, prefix: str) -> str:
    """Write a URDF to a fresh temporary file (atomic: written then renamed; one per trial)."""
    fd, tmp = tempfile.mkstemp(prefix=f".{prefix}-", suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    path = tmp[:-4] + ".urdf"
    os.replace(tmp, path)
    return path


def _quat_error(q_des: list[float], q: list[float]) -> np.ndarray:
    """Rotation vector taking orientation q to q_des (world frame) [rad]."""
    dq = p.getDifferenceQuaternion(q, q_des)
    axis, angle = p.getAxisAngleFromQuaternion(dq)
    if angle > math.pi:
        angle -= 2 * math.pi
    return np.asarray(axis) * angle


class TorqueArm(Finger):
    """An arm as a finger: `apply(force)` turns a desired fingertip force into joint torques.

    A subclass names the robot: `urdf`, the `flange` link the fingertip is fixed to at `stick` [m]
    along its z, the URDF edits it needs (`edits`: regular expression and replacement), the base's
    yaw [rad], the tool's pitch [rad] (the fingertip axis held toward the wall and down), the
    posture `rest` [rad] PyBullet's IK is pulled toward and the one it starts from (`ik_start`).
    """

    urdf: ClassVar[Path]
    flange: ClassVar[str]
    stick: ClassVar[float]
    edits: ClassVar[tuple[tuple[str, str], ...]] = ()
    base_yaw: ClassVar[float] = 0.0
    tool_pitch: ClassVar[float] = -math.pi / 2 - math.pi / 4  # flange z: toward the wall and down
    rest: ClassVar[tuple[float, ...]]
    #: the posture IK starts from [rad]; None: the URDF's zero posture (the Panda's has joint 4 on its limit)
    ik_start: ClassVar[tuple[float, ...] | None] = None
    Section: ClassVar[type[FingerSection]] = ArmSection
    #: the Cartesian damping at the `stiff` profile level [N s/m] (replay-notes: 10 rang at 60 N/m)
    stiff_damping: ClassVar[float] = 15.0

    def __init__(self, scene: Scene, profile: ReplayProfile, start: np.ndarray) -> None:
        cfg = profile.section(self.name)
        assert isinstance(cfg, ArmSection)  # the profile validated it with `Section`
        bc = scene.bc
        self.bc, self.scene, self.cfg = bc, scene, cfg
        self.radius = profile.fingertip_radius
        path = write_urdf(self.fingertip_urdf(self.radius), self.name)
        base = p.getQuaternionFromEuler([0.0, 0.0, self.base_yaw])
        # calculateJacobian answers in the base's frame (pybullet 3.2.7): this turns it into the world's
        self.base_rotation = np.asarray(p.getMatrixFromQuaternion(base)).reshape(3, 3)
        try:
            self.body = bc.loadURDF(
                path,
                basePosition=[cfg.base_x, 0, 0],
                baseOrientation=base,
                useFixedBase=True,
                flags=p.URDF_USE_INERTIA_FROM_FILE,
            )
        finally:
            os.unlink(path)
        self.joints = [
            j for j in range(bc.getNumJoints(self.body)) if bc.getJointInfo(self.body, j)[2] == p.JOINT_REVOLUTE
        ]
        self.joint_names = [bc.getJointInfo(self.body, j)[1].decode() for j in self.joints]
        self.link = bc.getNumJoints(self.body) - 1  # the fingertip
        self.limits = np.array([bc.getJointInfo(self.body, j)[8:10] for j in self.joints])
        for j in range(-1, bc.getNumJoints(self.body)):
            set_contact_dynamics(bc, self.body, 1.0, link=j)
        set_contact_dynamics(bc, self.body, scene.true.mu_finger, link=self.link)
        # rendered frames show the tip, not the arm
        bc.changeVisualShape(self.body, self.link, rgbaColor=COLOURS["finger"])
        for other in (scene.floor, scene.wall):
            bc.setCollisionFilterPair(self.body, other, self.link, -1, 0)
        bc.setJointMotorControlArray(self.body, self.joints, p.VELOCITY_CONTROL, forces=[0.0] * len(self.joints))
        self.orientation = list(p.getQuaternionFromEuler([0.0, self.tool_pitch, 0.0]))
        self.q_rest = self._solve_ik(np.asarray(start, dtype=float))
        for j, q in zip(self.joints, self.q_rest):
            bc.resetJointState(self.body, j, q, 0.0)
        self._margin = self._margins(np.asarray(self.q_rest))

    @classmethod
    def fingertip_urdf(cls, radius: float) -> str:
        """The robot's URDF without link visuals and collisions, with the `edits`, plus a fingertip."""
        text = cls.urdf.read_text()
        for pattern, replacement in ((r"<visual>.*?</visual>", ""), (r"<collision>.*?</collision>", ""), *cls.edits):
            text = re.sub(pattern, replacement, text, flags=re.DOTALL)
        tip = f"""
  <joint name="fingertip_joint" type="fixed">
    <parent link="{cls.flange}"/><child link="fingertip"/><origin rpy="0 0 0" xyz="0 0 {cls.stick}"/>
  </joint>
  <link name="fingertip">
    <inertial><origin rpy="0 0 0" xyz="0 0 0"/><mass value="0.02"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
    <collision><origin rpy="0 0 0" xyz="0 0 0"/><geometry><sphere radius="{radius}"/></geometry></collision>
  </link>
</robot>"""
        return text.replace("</robot>", tip)

    @classmethod
    def stiffness(cls, section: FingerSection) -> Stiffness:
        """Stiff along the planned force, soft across it (replay-notes); one damping in the plane and out of it."""
        assert isinstance(section, ArmSection)
        return Stiffness(
            section.stiffness_along,
            section.stiffness_across,
            section.stiffness_out_of_plane,
            section.damping,
            section.damping,
        )

    @classmethod
    def calibration_fields(cls, stiffness: float, factor: float) -> dict[str, float]:
        """Along and across alike; the stiff level also raises the damping."""
        k = factor * stiffness
        return {"stiffness_along": k, "stiffness_across": k} | ({"damping": cls.stiff_damping} if factor > 1 else {})

    def _solve_ik(self, target: np.ndarray) -> list[float]:
        """Joint angles putting the fingertip at `target` with the tool axis held; PyBullet's IK, then a
        damped least-squares refinement (its IK alone leaves about 2 mm, replay-notes)."""
        bc, orn = self.bc, self.orientation
        lower, upper = self.limits[:, 0].tolist(), self.limits[:, 1].tolist()
        for j, v in zip(self.joints, self.ik_start or ()):
            bc.resetJointState(self.body, j, v, 0.0)
        q = bc.calculateInverseKinematics(
            self.body,
            self.link,
            target.tolist(),
            orn,
            lowerLimits=lower,
            upperLimits=upper,
            jointRanges=[u - l for l, u in zip(lower, upper)],
            restPoses=list(self.rest),
            maxNumIterations=200,
        )
        q = list(q[: len(self.joints)])
        for _ in range(50):
            for j, v in zip(self.joints, q):
                bc.resetJointState(self.body, j, v, 0.0)
            state = bc.getLinkState(self.body, self.link, computeForwardKinematics=True)
            err = np.concatenate([target - np.asarray(state[4]), _quat_error(orn, state[5])])
            if np.linalg.norm(err[:3]) < 1e-5 and np.linalg.norm(err[3:]) < 1e-4:
                break
            J = self._jacobian(q)
            dq = J.T @ np.linalg.solve(J @ J.T + 1e-6 * np.eye(6), err)
            q = np.clip(np.asarray(q) + dq, self.limits[:, 0], self.limits[:, 1]).tolist()
        return [float(v) for v in q]

    def _jacobian(self, q: list[float]) -> np.ndarray:
        """The fingertip's 6 x 7 Jacobian at angles q, world frame: linear [m/rad] over angular [-]."""
        zeros = [0.0] * len(q)
        lin, ang = self.bc.calculateJacobian(self.body, self.link, [0.0, 0.0, 0.0], list(q), zeros, zeros)
        R = self.base_rotation
        return np.vstack([R @ np.asarray(lin), R @ np.asarray(ang)])

    def _state(self) -> tuple[list[float], list[float]]:
        states = self.bc.getJointStates(self.body, self.joints)
        return [float(s[0]) for s in states], [float(s[1]) for s in states]

    def _margins(self, q: np.ndarray) -> np.ndarray:
        """Each joint's distance from the nearer of its URDF limits at angles q [rad]."""
        return np.minimum(q - self.limits[:, 0], self.limits[:, 1] - q)

    def joint_margins(self) -> dict[str, float]:
        """Each joint's smallest distance from its URDF limits over the steps so far [rad]."""
        return {name: round(float(m), 4) for name, m in zip(self.joint_names, self._margin)}

    def tip(self) -> Tip:
        s = self.bc.getLinkState(self.body, self.link, computeLinkVelocity=True, computeForwardKinematics=True)
        return Tip(pos=np.asarray(s[4]), vel=np.asarray(s[6]))

    def apply(self, force: np.ndarray) -> None:
        bc, cfg = self.bc, self.cfg
        q, qd = self._state()
        self._margin = np.minimum(self._margin, self._margins(np.asarray(q)))
        n = len(q)
        tau = np.asarray(bc.calculateInverseDynamics(self.body, q, qd, [0.0] * n))
        J = self._jacobian(q)
        s = bc.getLinkState(self.body, self.link, computeLinkVelocity=True, computeForwardKinematics=True)
        omega = np.asarray(s[7])
        moment = cfg.orientation_stiffness * _quat_error(self.orientation, s[5]) - cfg.orientation_damping * omega
        tau += J[:3].T @ np.asarray(force) + J[3:].T @ moment
        if cfg.inner_damping > 0:  # not in the command: the force loop sees it as the arm's dynamics
            tau -= cfg.inner_damping * (J[:3].T @ (J[:3] @ np.asarray(qd)))
        # null space of the fingertip task: a soft pull to the start posture, joint damping
        N = np.eye(n) - J.T @ np.linalg.solve(J @ J.T, J)  # I - J^T (J^T)^+ for a full-rank 6 x 7 J
        tau += N @ (cfg.posture_stiffness * (np.asarray(self.q_rest) - q) - cfg.posture_damping * np.asarray(qd))
        bc.setJointMotorControlArray(self.body, self.joints, p.TORQUE_CONTROL, forces=tau.tolist())

    def frames(self) -> dict[str, tuple[list[float], list[float]]]:
        """World poses of the arm's links and the fingertip, for a recording."""
        out = {}
        for j in range(self.bc.getNumJoints(self.body)):
            s = self.bc.getLinkState(self.body, j, computeForwardKinematics=True)
            name = "fingertip" if j == self.link else f"{self.name}_link_{j + 1}"
            out[name] = (list(s[4]), list(s[5]))
        return out
