"""The KUKA iiwa (pybullet_data `kuka_iiwa/model.urdf`) with a spherical fingertip, torque-controlled (arm.py)."""

from __future__ import annotations

from pathlib import Path

import pybullet_data
from pydantic import Field

from ._base import register
from .arm import ArmSection, TorqueArm


class IiwaSection(ArmSection):
    """The torque-controlled KUKA iiwa: Cartesian impedance at the fingertip + planned force feed-forward.

    The reference uses 30 N/m both ways, since 300 N/m along the planned force pressed about three
    times the planned force. The base sits `base_x` from the wall: every joint stays 0.67 rad or
    more from its limits through the whole pivot of gear 1.
    """

    base_x: float = Field(0.85, gt=0, description="base distance from the wall along x [m]")


@register
class IiwaFinger(TorqueArm):
    """The 7-joint KUKA LBR iiwa, its fingertip 60 mm beyond the flange (link 7)."""

    name = "iiwa"
    summary = "the torque-controlled KUKA iiwa"
    Section = IiwaSection
    urdf = Path(pybullet_data.getDataPath()) / "kuka_iiwa" / "model.urdf"
    flange = "lbr_iiwa_link_7"
    stick = 0.06  # fingertip sphere centre from the flange (link 7 origin) along its z [m]
    rest = (0.0, 0.6, 0.0, -1.6, 0.0, 1.0, 0.0)
