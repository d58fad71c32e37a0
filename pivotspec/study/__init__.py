"""Studies that plan and replay several specs: the mass-mismatch study (docs/replay.md).

`massmismatch` plans, replays and writes the record; `stats` holds its statistics (Wilson
intervals, one-sided Fisher tests, verdicts); `defaults` what the study runs without spec files.
"""

from .defaults import FULL, PARTS, QUICK, SWEEP_DIR, Part, Scope, default_targets
from .massmismatch import STUDY_FILE, StudyConfig, Target, record_text, run_study

__all__ = [
    "FULL",
    "PARTS",
    "QUICK",
    "STUDY_FILE",
    "SWEEP_DIR",
    "Part",
    "Scope",
    "StudyConfig",
    "Target",
    "default_targets",
    "record_text",
    "run_study",
]
