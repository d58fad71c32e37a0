"""Mass uncertainty eps [N], paper eqs. (6)-(10), model.md 3.1, 3.3 and 3.6 item 1."""

from __future__ import annotations

from pivotspec import mechanics

from ._base import MarginInfo, UncertaintySet, register


@register
class Mass(UncertaintySet):
    """The weight becomes mg + eps: eps+ a lighter part, eps- a heavier one (both >= 0, in N)."""

    name = "mass"
    si_unit = "N"
    tolerance = 1e-6
    tolerance_source = "issue 5: margins agree to 1e-6 N (eps)"
    cap_field = "eps_max"
    margins = (
        MarginInfo("eps_plus", "eps+*", "N", 1.0, "tolerable weight decrease"),
        MarginInfo("eps_minus", "eps-*", "N", 1.0, "tolerable weight increase"),
    )

    def scale(self, prob):
        return abs(prob.mg)

    def rows(self, prob, pos, f_x, f_y):
        # the cap eps_max (default |mg|) keeps the "-" LP bounded where C_x <= 0 (model.md 3.6 item 1)
        return mechanics.mass_rows(pos, f_x, f_y, prob.mu_A, prob.mg, self.cap(prob))

    def closed_forms(self, prob, pos, f_x, f_y):
        return mechanics.mass_margins(pos, f_x, f_y, prob.mu_A, prob.mg, self.cap(prob))
