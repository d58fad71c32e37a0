"""Mass uncertainty eps [N], paper eqs. (6)-(10), model.md 3.1, 3.3 and 3.6 item 1."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from pivotspec import mechanics

from ._base import MarginInfo, ProblemLike, UncertaintySet, register

if TYPE_CHECKING:
    from ..models import Spec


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

    def default_cap(self, spec: Spec) -> float:
        return abs(spec.mg)  # eps_max = |mg|: the part may not weigh less than nothing (model.md 3.6 item 1)

    def scale(self, prob: ProblemLike) -> float:
        return abs(prob.mg)

    def rows(self, prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any) -> mechanics.MarginLP:
        # the cap eps_max keeps the "-" LP bounded where C_x <= 0 (model.md 3.6 item 1)
        return mechanics.mass_rows(pos, f_x, f_y, prob.mu_A, prob.mg, self.cap(prob))

    def closed_forms(self, prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any) -> tuple[Any, Any]:
        return mechanics.mass_margins(pos, f_x, f_y, prob.mu_A, prob.mg, self.cap(prob))
