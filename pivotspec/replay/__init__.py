"""pivotspec.replay: replay a plan in PyBullet, judge it, run seeded trials, record MCAP; keep
each trial's measured-against-planned series and rendered frames in RUN_DIR/replay/ (store.py).

Reads plans through `pivotspec.model` only (no Pyomo, CasADi or CVXPY): docs/replay.md.
"""

from .mpc import CONTROLS, MpcSettings
from .profiles import ReplayProfile, load_replay_profile, profile_names
from .trial import FINGERS, Perturbation, TrialSpec, run_trial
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
                     "FINGERS",
                     "TRIALS_FILE",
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
