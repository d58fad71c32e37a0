"""Centre-of-mass uncertainty r [m], paper eqs. (11)-(12), model.md 3.2, 3.3 and 3.6 item 4."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from pivotspec import mechanics

from ._base import MarginInfo, ProblemLike, UncertaintySet, register

if TYPE_CHECKING:
    from ..models import Spec
    from ..physical import Issue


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

    def spec_issues(self, spec: Spec) -> list[Issue]:
        mu_B = spec.contacts.floor.mu
        if spec.robustness.com_bound == "sum" and mu_B >= 1:
            return [
                (
                    ("contacts", "floor", "mu"),
                    "mu_B < 1 for CoM uncertainty: (12b) divides by 1 - mu_B (model.md 3.6 item 4)",
                    mu_B,
                )
            ]
        return []

    def undefined(self, prob: ProblemLike) -> str | None:
        if prob.com_variant == "sum" and prob.mu_B >= 1:
            return "(12b) as printed divides by 1 - mu_B: undefined for mu_B >= 1 (model.md 3.6 item 4)"
        return None

    def scale(self, prob: ProblemLike) -> float:
        return prob.geom.w_wall

    def rows(self, prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any) -> mechanics.MarginLP:
        return mechanics.com_rows(pos, f_x, f_y, prob.mu_A, prob.mu_B, prob.mg, prob.com_variant, self.cap(prob))

    def closed_forms(self, prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any) -> tuple[Any, Any]:
        return mechanics.com_margins(pos, f_x, f_y, prob.mu_A, prob.mu_B, prob.mg, prob.com_variant, self.cap(prob))
