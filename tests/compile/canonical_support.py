"""What the canonical-plan tests compare (docs/selection.md): per-knot quantities at the 1e-6 scale."""

from __future__ import annotations

from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
FIELDS = ("theta", "p_y", "f_nP", "f_tP", "f_nA", "f_nB")
MARGINS = ("eps_plus", "eps_minus", "r_plus", "r_minus", "delta_plus", "delta_minus")


def plan_arrays(plan) -> dict[str, np.ndarray]:
    """Every knot's angle, finger position, forces and margins (SI; an infeasible LP's margin is nan)."""
    out = {f: np.asarray(getattr(plan.knots, f), dtype=float) for f in FIELDS}
    out |= {f: np.asarray([np.nan if v is None else v for v in plan.margins.of(f)], dtype=float) for f in MARGINS}
    return out


def moved(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> dict[str, float]:
    """Largest per-knot change of each quantity in units of its scale 1e-6 x (1 + max |value|): <= 1 is unmoved."""
    return {f: float(np.nanmax(np.abs(a[f] - b[f])) / (1e-6 * (1.0 + np.nanmax(np.abs(a[f]))))) for f in a}
