"""What `pivotspec study mass-mismatch` runs when given no spec files (issue 26).

Gear 1 of Table IV (true part 140 g, planned 100, 110, 140 and 170 g) and peg 1 (true part 45 g,
planned 32, 35, 45 and 55 g: the same ratios, rounded to whole grams), each as a paper-faithful
and an execution-limited sweep of both formulations. The sweeps are package data
(pivotspec.paths.SPEC_DIR), so an installed pivotspec runs the default study from any folder.
"""

from __future__ import annotations

from dataclasses import dataclass

from pivotspec.paths import SPEC_DIR
from pivotspec.replay.fingers import fingers as finger_names
from pivotspec.spec import load_specs

from .massmismatch import Target

SWEEP_DIR = SPEC_DIR / "sweeps"


@dataclass(frozen=True)
class Part:
    """A part of the default study: its name, true mass [kg] and sweep files (in SWEEP_DIR)."""

    name: str
    true_mass: float
    sweeps: tuple[str, ...]


PARTS = (
    Part("gear1", 0.140, ("gear1-mass-mismatch.yaml", "gear1-mass-mismatch-exec.yaml")),
    Part("peg1", 0.045, ("peg1-mass-mismatch.yaml", "peg1-mass-mismatch-exec.yaml")),
)


@dataclass(frozen=True)
class Scope:
    """How much the study runs: trials per mass cell (gear 1's, Table IV, and peg 1's; given
    spec files use `trials`), per friction-sweep cell, and which fingers, profiles and friction
    levels it covers (levels beside the mass cells' error; () runs no friction sweep)."""

    trials: int
    peg_trials: int
    friction_trials: int
    fingers: tuple[str, ...]
    profiles: tuple[str, ...]
    friction_levels: tuple[float, ...]


FULL = Scope(
    trials=50,
    peg_trials=20,
    friction_trials=20,
    fingers=finger_names(),  # every registered finger
    profiles=("default", "stiff"),
    friction_levels=(0.0, 0.1, 0.2, 0.3),
)
#: every plan, one finger and profile, two trials a cell and no friction sweep: a smoke run that
#: fits in 5 minutes on 2 cores from nothing (docs/replay.md)
QUICK = Scope(
    trials=2, peg_trials=2, friction_trials=2, fingers=("floating",), profiles=("default",), friction_levels=()
)


def default_targets(scope: Scope) -> list[Target]:
    """The default study's targets: every part's sweeps, expanded, with the scope's trial counts."""
    trials = {"gear1": scope.trials, "peg1": scope.peg_trials}
    return [
        Target(p.name, p.true_mass, tuple(s for name in p.sweeps for s in load_specs(SWEEP_DIR / name)), trials[p.name])
        for p in PARTS
    ]


__all__ = ["FULL", "PARTS", "QUICK", "SWEEP_DIR", "Part", "Scope", "default_targets"]
