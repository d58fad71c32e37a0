"""Which tolerance each check uses, and where it comes from (docs/certificate.md).

Residual checks take their tolerance from the certification tolerances of the solver profile
that produced the plan (``plan.solver["profile"]``): the plan is held to exactly the standard the
solver stage claimed to meet. Margin comparisons use each kind's own `tolerance` (the registry;
issue 5's fixed accuracy for the shipped kinds: 1e-6 N for eps, 1e-6 mm for r, 1e-6 for delta).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from pivotspec.model import uncertainty_set
from pivotspec.solve import SolverProfile, load_profile

#: Residual family -> the profile tolerance it is held to.
PROFILE_FIELD = {
    "equilibrium": "constraint_violation",  # eq. (1) rows of the MPEC
    "slip": "constraint_violation",  # eq. (4) rows
    "cone": "constraint_violation",  # finger friction cone at the unpaired knot
    "kinematics": "constraint_violation",  # theta and p_y updates
    "complementarity": "complementarity",  # eq. (5) natural residual min(a, b)
    "bounds": "bound_violation",  # variable bounds (state, input, contact forces, rates)
    "boundary": "bound_violation",  # fixed variables theta_0, p_y,0, theta_N
    "consistency": "bound_violation",  # recomputed fields (t = k dt, world positions by FK)
    "execution": "constraint_violation",  # force and rotation-rate limits (docs/execution.md)
    "constraint": "constraint_violation",  # a measured quantity against a limit of the spec
}


@dataclass(frozen=True)
class Tolerance:
    """A tolerance (in the unit of the check it applies to) and a sentence saying where it comes from."""

    value: float
    source: str


def residual_tolerances(profile: str | Path | SolverProfile) -> dict[str, Tolerance]:
    """Tolerance of every residual family from the certification tolerances of ``profile``.

    Raises FileNotFoundError for a profile name that is not shipped in ``solvers/``.
    """
    prof = load_profile(profile)
    tol = prof.tolerances
    return {
        family: Tolerance(getattr(tol, field), f"solver profile {prof.name!r}: tolerances.{field}")
        for family, field in PROFILE_FIELD.items()
    }


def margin_tolerance(kind: str) -> Tolerance:
    """Agreement tolerance for margins of the registered kind ``kind`` (mass N, com m, friction -)."""
    u = uncertainty_set(kind)
    return Tolerance(u.tolerance, u.tolerance_source)
