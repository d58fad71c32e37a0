"""The KUKA iiwa (pybullet_data `kuka_iiwa/model.urdf`) with a spherical fingertip, torque-controlled.

Every step: tau = ID(q, qdot, 0) (gravity and Coriolis, `calculateInverseDynamics`)
             + J_v^T f (the controller's fingertip force: planned feed-forward + impedance)
             + J_w^T (orientation stiffness and damping) + a null-space posture term,
with J from `calculateJacobian` at the fingertip link's origin (the sphere centre). Joint values go
to PyBullet as Python lists (numpy arrays crash both calls in pybullet 3.2.7). The fingertip is a
fixed link added to a copy of the URDF (written atomically, mesh paths made absolute); only the
fingertip collides, with the part only: the arm's links pass through the floor and wall.
"""

from __future__ import annotations

import math
import os
import re
import tempfile
from pathlib import Path

import numpy as np
import pybullet_data

from ._quiet import pybullet as p
from .fingers import Tip
from .profiles import ReplayProfile
from .scene import COLOURS, Scene, set_contact_dynamics

URDF = Path(pybullet_data.getDataPath()) / "kuka_iiwa" / "model.urdf"
STICK = 0.06  # fingertip sphere centre from the flange (link 7 origin) along its z [m]
TOOL_AXIS = np.array([-math.sqrt(0.5), 0.0, -math.sqrt(0.5)])  # flange z: toward the wall and down


def fingertip_urdf(radius: float) -> str:
    """The iiwa URDF without meshes' relative paths, link visuals and link collisions, plus a fingertip."""
    text = URDF.read_text()
    text = re.sub(r"<visual>.*?</visual>", "", text, flags=re.DOTALL)
    text = re.sub(r"<collision>.*?</collision>", "", text, flags=re.DOTALL)
    tip = f"""
  <joint name="fingertip_joint" type="fixed">
    <parent link="lbr_iiwa_link_7"/><child link="fingertip"/><origin rpy="0 0 0" xyz="0 0 {STICK}"/>
  </joint>
  <link name="fingertip">
    <inertial><origin rpy="0 0 0" xyz="0 0 0"/><mass value="0.02"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
    <collision><origin rpy="0 0 0" xyz="0 0 0"/><geometry><sphere radius="{radius}"/></geometry></collision>
  </link>
</robot>"""
    return text.replace("</robot>", tip)


def write_urdf(text: str) -> str:
    """Write a URDF to a fresh temporary file (atomic: written then renamed; one per trial)."""
    fd, tmp = tempfile.mkstemp(prefix=".iiwa-", suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    path = tmp[:-4] + ".urdf"
    os.replace(tmp, path)
    return path


def _quat_error(q_des, q) -> np.ndarray:
    """Rotation vector taking orientation q to q_des (world frame) [rad]."""
    dq = p.getDifferenceQuaternion(q, q_des)
    axis, angle = p.getAxisAngleFromQuaternion(dq)
    if angle > math.pi:
        angle -= 2 * math.pi
    return np.asarray(axis) * angle


class IiwaFinger:
    """The arm as a finger: `apply(force)` turns a desired fingertip force into joint torques."""

    kind = "iiwa"

    def __init__(self, scene: Scene, profile: ReplayProfile, start: np.ndarray):
        bc = scene.bc
        self.bc, self.scene, self.cfg = bc, scene, profile.iiwa
        self.radius = profile.fingertip_radius
        path = write_urdf(fingertip_urdf(self.radius))
        try:
            self.body = bc.loadURDF(path, basePosition=[self.cfg.base_x, 0, 0], useFixedBase=True,
                                    flags=p.URDF_USE_INERTIA_FROM_FILE)
        finally:
            os.unlink(path)
        self.joints = [j for j in range(bc.getNumJoints(self.body)) if bc.getJointInfo(self.body, j)[2] == p.JOINT_REVOLUTE]
        self.link = bc.getNumJoints(self.body) - 1  # the fingertip
        self.limits = np.array([bc.getJointInfo(self.body, j)[8:10] for j in self.joints])
        for j in range(-1, bc.getNumJoints(self.body)):
            set_contact_dynamics(bc, self.body, 1.0, link=j)
        set_contact_dynamics(bc, self.body, scene.true.mu_finger, link=self.link)
        bc.changeVisualShape(self.body, self.link, rgbaColor=COLOURS["finger"])  # rendered frames show the tip, not the arm
        for other in (scene.floor, scene.wall):
            bc.setCollisionFilterPair(self.body, other, self.link, -1, 0)
        bc.setJointMotorControlArray(self.body, self.joints, p.VELOCITY_CONTROL, forces=[0.0] * len(self.joints))
        self.q_rest = self._solve_ik(np.asarray(start, dtype=float))
        self.orientation = list(p.getQuaternionFromEuler([0.0, -math.pi / 2 - math.pi / 4, 0.0]))
        for j, q in zip(self.joints, self.q_rest):
            bc.resetJointState(self.body, j, q, 0.0)

    def _solve_ik(self, target: np.ndarray) -> list[float]:
        """Joint angles putting the fingertip at `target` with the tool axis held; PyBullet's IK, then a
        damped least-squares refinement (its IK alone leaves about 2 mm, replay-notes)."""
        bc = self.bc
        orn = p.getQuaternionFromEuler([0.0, -math.pi / 2 - math.pi / 4, 0.0])
        lower, upper = self.limits[:, 0].tolist(), self.limits[:, 1].tolist()
        rest = [0.0, 0.6, 0.0, -1.6, 0.0, 1.0, 0.0]
        q = bc.calculateInverseKinematics(self.body, self.link, target.tolist(), orn, lowerLimits=lower, upperLimits=upper,
                                          jointRanges=[u - l for l, u in zip(lower, upper)], restPoses=rest, maxNumIterations=200)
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
        zeros = [0.0] * len(q)
        lin, ang = self.bc.calculateJacobian(self.body, self.link, [0.0, 0.0, 0.0], list(q), zeros, zeros)
        return np.vstack([np.asarray(lin), np.asarray(ang)])

    def _state(self) -> tuple[list[float], list[float]]:
        states = self.bc.getJointStates(self.body, self.joints)
        return [float(s[0]) for s in states], [float(s[1]) for s in states]

    def joint_margin(self) -> float:
        """Smallest distance of any joint from its limits [rad]."""
        q = np.asarray(self._state()[0])
        return float(np.min(np.minimum(q - self.limits[:, 0], self.limits[:, 1] - q)))

    def tip(self) -> Tip:
        s = self.bc.getLinkState(self.body, self.link, computeLinkVelocity=True, computeForwardKinematics=True)
        return Tip(pos=np.asarray(s[4]), vel=np.asarray(s[6]))

    def apply(self, force: np.ndarray) -> None:
        bc, cfg = self.bc, self.cfg
        q, qd = self._state()
        n = len(q)
        tau = np.asarray(bc.calculateInverseDynamics(self.body, q, qd, [0.0] * n))
        J = self._jacobian(q)
        s = bc.getLinkState(self.body, self.link, computeLinkVelocity=True, computeForwardKinematics=True)
        omega = np.asarray(s[7])
        moment = cfg.orientation_stiffness * _quat_error(self.orientation, s[5]) - cfg.orientation_damping * omega
        tau += J[:3].T @ np.asarray(force) + J[3:].T @ moment
        # null space of the fingertip task: a soft pull to the start posture, joint damping
        N = np.eye(n) - J.T @ np.linalg.solve(J @ J.T, J)  # I - J^T (J^T)^+ for a full-rank 6 x 7 J
        tau += N @ (cfg.posture_stiffness * (np.asarray(self.q_rest) - q) - cfg.posture_damping * np.asarray(qd))
        bc.setJointMotorControlArray(self.body, self.joints, p.TORQUE_CONTROL, forces=tau.tolist())

    def frames(self) -> dict[str, tuple[list[float], list[float]]]:
        """World poses of the arm's links and the fingertip, for a recording."""
        out = {}
        for j in range(self.bc.getNumJoints(self.body)):
            s = self.bc.getLinkState(self.body, j, computeForwardKinematics=True)
            name = "fingertip" if j == self.link else f"iiwa_link_{j + 1}"
            out[name] = (list(s[4]), list(s[5]))
        return out
