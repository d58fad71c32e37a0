"""Canonical plans (docs/selection.md, issue 25): the selected plan is an isolated, tightly converged
point, so rounding cannot move it.

A change of 1e-9 relative in the mass used to move gear 1's bilevel-mass plan by 0.075 rad, 9.2 mm
and 7.4 N at some knot (the same worst case): the plan was whichever member of the optimal set IPOPT
landed on. With the selection stage no knot's angle, finger position, force or margin may move by
more than 1e-6 of that quantity's scale, 1e-6 x (1 + its largest magnitude), SI.
"""

from __future__ import annotations

import pytest
from canonical_support import ROOT, moved, plan_arrays

from pivotspec.api import solve_spec
from pivotspec.spec import Spec, load_spec


def with_mass(spec: Spec, factor: float) -> Spec:
    data = spec.model_dump()
    data["object"]["mass"] *= factor
    return type(spec).model_validate(data)


@pytest.mark.parametrize("stem", ["gear1-bilevel-mass", "peg2-bilevel-mass", "gear1-bilevel-com"])
def test_a_rounding_change_of_the_mass_moves_no_knot(solved, stem):
    plan = solved[stem].plan
    other = solve_spec(with_mass(load_spec(ROOT / "specs" / f"{stem}.yaml"), 1 + 1e-9)).plan
    assert plan.status == other.status == "optimal"
    assert plan.selection.status == other.selection.status == "optimal"
    change = moved(plan_arrays(plan), plan_arrays(other))
    assert max(change.values()) <= 1.0, change


def test_the_kkt_and_the_aligned_path_select_the_same_plan(solved):
    # the two reformulations reach primary plans 0.66 rad apart (docs/selection.md); the selection
    # problem is the same for both, and from the same start it picks the same plan
    plan = solved["gear1-bilevel-mass"].plan
    spec = load_spec(ROOT / "specs" / "gear1-bilevel-mass.yaml")
    data = spec.model_dump()
    data["robustness"]["reformulation"] = "aligned"
    aligned = solve_spec(type(spec).model_validate(data)).plan
    change = moved(plan_arrays(plan), plan_arrays(aligned))
    assert max(change.values()) <= 1.0, change


def test_the_selected_plan_keeps_the_primary_optimum(solved):
    plan = solved["gear1-bilevel-mass"].plan
    sel = plan.selection
    primary, held = sel.primary, sel.held
    assert held["plus"] == pytest.approx((1 - sel.slack) * primary["plus"], rel=1e-15)
    assert plan.margins.worst["eps_plus"].value >= held["plus"] - 1e-12
    assert plan.margins.worst["eps_minus"].value >= held["minus"] - 1e-12
    selection = plan.solver["stages"][-1]
    assert selection["stage"] == "selection" and selection["status"] == "optimal"
    assert sel.value == pytest.approx(selection["objective"], rel=1e-12) == plan.mpec["objective"]
