"""Wall-friction uncertainty delta_A [-]: pivotspec's own extension, not the paper's (model.md 4)."""

from __future__ import annotations

from pivotspec import mechanics

from ._base import MarginInfo, UncertaintySet, register


@register
class Friction(UncertaintySet):
    """mu_A becomes mu_A + delta_A: delta+ a larger wall friction, delta- a smaller one (>= 0, unitless)."""

    name = "friction"
    si_unit = "1"
    tolerance = 1e-6
    tolerance_source = "issue 5: margins agree to 1e-6 (delta)"
    extension = True
    cap_field = "delta_max"
    margins = (
        MarginInfo("delta_plus", "delta+* (ours)", "-", 1.0, "tolerable increase of mu_A"),
        MarginInfo("delta_minus", "delta-* (ours)", "-", 1.0, "tolerable decrease of mu_A"),
    )

    def scale(self, prob):
        return 1.0

    def rows(self, prob, pos, f_x, f_y):
        # the cap delta_max (default mu_A: a coefficient cannot drop below 0, model.md 4)
        return mechanics.friction_rows(pos, f_x, f_y, prob.mu_A, prob.mg, self.cap(prob))

    def closed_forms(self, prob, pos, f_x, f_y):
        return mechanics.friction_margins(pos, f_x, f_y, prob.mu_A, prob.mg, self.cap(prob))
