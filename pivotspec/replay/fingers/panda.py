"""The Franka Emika Panda (pybullet_data `franka_panda/panda.urdf`) with a spherical fingertip in
place of its gripper, torque-controlled (arm.py)."""

from __future__ import annotations

import math
from pathlib import Path

import pybullet_data
from pydantic import Field

from ._base import register
from .arm import ArmSection, TorqueArm


class PandaSection(ArmSection):
    """The torque-controlled Franka Emika Panda: Cartesian impedance at the fingertip + planned force feed-forward."""

    base_x: float = Field(0.7, gt=0, description="base distance from the wall along x [m]")


@register
class PandaFinger(TorqueArm):
    """The 7-joint Panda facing the wall, its gripper replaced by a fingertip at the grasp point
    (105 mm beyond the hand's frame, between where the gripper's fingertips would be)."""

    name = "panda"
    summary = "the torque-controlled Franka Emika Panda"
    Section = PandaSection
    urdf = Path(pybullet_data.getDataPath()) / "franka_panda" / "panda.urdf"
    flange = "panda_hand"
    stick = 0.105  # fingertip sphere centre from the hand's frame along its z [m] (the URDF's grasp target)
    # the gripper goes (its fingers, their joints and the grasp target); every link's inertia in the
    # URDF is the placeholder 0.1 kg m^2, which makes the hand alone weigh about 10 kg at the
    # fingertip (0.1 / 0.1^2): the force loop then knocked the finger off the part within 0.2 s
    # (docs/replay.md, "The Panda"); 0.002 kg m^2 is the size of a real hand's
    edits = (
        *(
            (pattern, "")
            for pattern in (
                r'<link name="panda_leftfinger">.*?</link>',
                r'<link name="panda_rightfinger">.*?</link>',
                r'<joint name="panda_finger_joint\d".*?</joint>',
                r'<link name="panda_grasptarget">.*?</link>',
                r'<joint name="panda_grasptarget_hand".*?</joint>',
            )
        ),
        (
            r'<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>',
            '<inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/>',
        ),
    )
    base_yaw = math.pi  # facing the wall: the Panda's first joint cannot turn it half round
    # the fingertip axis straight down: 45 deg toward the wall (the iiwa's) needs joint 6 past its limit
    tool_pitch = -math.pi
    rest = (0.0, 0.3, 0.0, -2.0, 0.0, 2.0, 0.8)
    ik_start = rest
