"""The lexicographic objective (docs/beyond.md): a second solve of the robust MPEC after the weighted one.

The weighted objective t+ + alpha t- (eq. 17) gives away the secondary margin t- for any gain of
the primary t+. The lexicographic second solve keeps the first solve's compiled model and point
(the warm start), holds the primary at t+ >= F t+_1 (F = `robustness.primary_fraction`, t+_1 the
first solve's optimum) and maximises t- + alpha t+: alpha only breaks ties, so that t+ stays the
plan's worst primary margin instead of resting anywhere above F t+_1.
"""

from __future__ import annotations

import pyomo.core as pyo


def hold_primary(model: pyo.ConcreteModel, fraction: float, alpha: float) -> dict[str, float]:
    """Turn a solved robust model (`m.t`, `m.objective` of eq. 17) into the second stage: add the row
    t+ >= fraction * t+_1 and make the objective t- + alpha t+. Returns what was held (the unit of t)."""
    first = float(model.t["plus"].value)
    held = fraction * first
    model.hold_primary = pyo.Constraint(
        expr=model.t["plus"] >= held, doc="lexicographic: primary margin held [N, m or -]"
    )
    model.objective.set_value(model.t["minus"] + alpha * model.t["plus"])
    # the row is in the margins' unit like t itself (compile.robust scales both)
    model.scaling_factor[model.hold_primary] = model.scaling_factor[model.t["plus"]]
    return {"fraction": fraction, "first_optimum": first, "held_at": held}
