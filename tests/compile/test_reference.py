"""The 12 shipped specs give the plans they gave before the pivotspec/model refactor (issue 8):
against tests/data/reference-margins.json, made with benchmarks/make_reference_margins.py on the
commit before the change.

What is compared is what the optimisation determines: the status, the objective of the plan's own
problem (`multistart.score`: t+ + alpha t-, or minus the tracking cost (13a) of a benchmark plan;
added to the file on 2026-12-18), which must not be worse, and, where the objective is the
reference's (the same optimum), the worst-case margins of the planned kind (the t+ and t- that
eq. (17) maximises). The margins at the other knots, and the margins of kinds the plan
was not made for, are not: the objective sees only the worst knot, so they are free within the
feasible set, and IPOPT on another CPU lands elsewhere in it. Measured on two machines with the
same pinned Pyomo, CasADi and IPOPT: gear-1 bilevel-mass eps+ at knot 58 1.055 N on one and
1.373 N on the other, delta+* 0.242 against 0.205, while eps+* agreed to 1.6e-10 N.

gear2-bilevel-com was recorded again on 2026-12-18, when IPOPT's BLAS was put on one thread
(`engines.one_blas_thread`): with two threads it reached r-* 1.355525 mm, with one 1.354957 mm
(r+* unchanged to 3e-12 mm), and which one a user got depended on the core count.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from pivotspec.model import MARGIN_FIELDS
from pivotspec.solve.multistart import score

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = json.loads((ROOT / "tests" / "data" / "reference-margins.json").read_text())


@pytest.mark.parametrize("stem", sorted(REFERENCE))
def test_shipped_plan_matches_the_reference(solved, stem):
    ref, plan = REFERENCE[stem], solved[stem].plan
    assert plan.status == ref["status"]
    assert plan.margins.knots == ref["margins"]["knots"]
    got, want = score(plan), ref["score"]
    # never worse than before (relative 1e-6, issue 15's tolerance on results)
    assert got >= want - 1e-6 * abs(want)
    if math.isclose(got, want, rel_tol=1e-9):
        # the same optimum: the same worst cases of the planned kind (another local optimum, as
        # gear2-bilevel-com reaches with a different rounding, has its own)
        for field in MARGIN_FIELDS.get(plan.spec["robustness"]["uncertainty"], ()):  # none for a benchmark plan
            assert plan.margins.worst[field].value == pytest.approx(ref["margins"]["worst"][field]["value"], abs=1e-9), field
