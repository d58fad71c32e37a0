"""Wall-friction uncertainty delta_A [-]: pivotspec's own extension, not the paper's (model.md 4)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from pivotspec import mechanics

from ._base import MarginInfo, ProblemLike, UncertaintySet, register

if TYPE_CHECKING:
    from ..models import Spec
    from ..physical import Issue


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

    def default_cap(self, spec: Spec) -> float:
        return spec.contacts.wall.mu  # delta_max = mu_A: a coefficient cannot drop below 0 (model.md 4)

    def spec_issues(self, spec: Spec) -> list[Issue]:
        if spec.robustness.delta_max is not None and spec.robustness.delta_max > 0:
            return []  # its default is mu_A, so mu_A = 0 leaves no cap
        why = "mu_A > 0, or a robustness.delta_max > 0: the friction LPs' cap delta_max defaults to mu_A (model.md 4)"
        return [(("contacts", "wall", "mu"), why, spec.contacts.wall.mu)]

    def scale(self, prob: ProblemLike) -> float:
        return 1.0

    def rows(self, prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any) -> mechanics.MarginLP:
        return mechanics.friction_rows(pos, f_x, f_y, prob.mu_A, prob.mg, self.cap(prob))

    def closed_forms(self, prob: ProblemLike, pos: mechanics.Positions, f_x: Any, f_y: Any) -> tuple[Any, Any]:
        return mechanics.friction_margins(pos, f_x, f_y, prob.mu_A, prob.mg, self.cap(prob))
