"""Centre-of-mass uncertainty r [m], paper eqs. (11)-(12), model.md 3.2, 3.3 and 3.6 item 4."""

from __future__ import annotations

from pivotspec import mechanics

from ._base import MarginInfo, UncertaintySet, register


@register
class CoM(UncertaintySet):
    """The CoM shifts by r along world x: r+ away from the wall, r- toward it (both >= 0, in m)."""

    name = "com"
    si_unit = "m"
    tolerance = 1e-9
    tolerance_source = "issue 5: margins agree to 1e-6 mm (r)"
    cap_field = None
    margins = (
        MarginInfo("r_plus", "r+*", "mm", 1e3, "tolerable CoM shift away from the wall"),
        MarginInfo("r_minus", "r-*", "mm", 1e3, "tolerable CoM shift toward the wall"),
    )

    def undefined(self, prob):
        if prob.com_variant == "sum" and prob.mu_B >= 1:
            return "(12b) as printed divides by 1 - mu_B: undefined for mu_B >= 1 (model.md 3.6 item 4)"
        return None

    def scale(self, prob):
        return prob.geom.w_wall

    def rows(self, prob, pos, f_x, f_y):
        return mechanics.com_rows(pos, f_x, f_y, prob.mu_A, prob.mu_B, prob.mg, prob.com_variant, self.cap(prob))

    def closed_forms(self, prob, pos, f_x, f_y):
        return mechanics.com_margins(pos, f_x, f_y, prob.mu_A, prob.mu_B, prob.mg, prob.com_variant, self.cap(prob))
