"""pivotspec.replay: replay a plan in PyBullet, judge it, run seeded trials, record MCAP; keep
each trial's measured-against-planned series and rendered frames in RUN_DIR/replay/ (store.py).

The fingers are a registry (`pivotspec.replay.fingers`: `fingers()`, `finger(name)`, `register`).
Reads plans through `pivotspec.model` only (no Pyomo, CasADi or CVXPY): docs/replay.md.
"""

from .fingers import Finger, FingerSection
from .mpc import CONTROLS, MpcSettings
from .profiles import ReplayProfile, load_replay_profile, profile_names
from .trial import Perturbation, TrialSpec, run_trial
from .trials import (
    TRIALS_FILE,
    ReplayInputError,
    RunPlan,
    load_run,
    replay_run,
    run_specs,
    summarize,
    trial_specs,
    verdict_counts,
)

__all__ = [
    "CONTROLS",
    "TRIALS_FILE",
    "Finger",
    "FingerSection",
    "MpcSettings",
    "Perturbation",
    "ReplayInputError",
    "ReplayProfile",
    "RunPlan",
    "TrialSpec",
    "load_replay_profile",
    "load_run",
    "profile_names",
    "replay_run",
    "run_specs",
    "run_trial",
    "summarize",
    "trial_specs",
    "verdict_counts",
]
