"""The registry of fingers: what presses the part in a replay (docs/replay.md, "Fingers").

A finger is one module with `@register` on a subclass of `Finger` (`_base.py`): its name, its
section of the replay profile, its impedance, its placement, limits and control. The replay, the
CLI (`--finger`, `--fingers`), the study, the profiles and the calibration iterate `fingers()`.
"""

from __future__ import annotations

from ._base import Finger, FingerSection, Stiffness, Tip, finger, fingers, register, unregister

# importing a finger's module registers it; this order is the order of every list
from . import floating  # noqa: F401  isort: skip
from . import iiwa  # noqa: F401  isort: skip
from . import panda  # noqa: F401  isort: skip

__all__ = ["Finger", "FingerSection", "Stiffness", "Tip", "finger", "fingers", "register", "unregister"]
