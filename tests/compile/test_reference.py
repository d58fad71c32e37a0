"""The 12 shipped specs give the plans they gave before the pivotspec/model refactor (issue 8):
margins and worst-case knots against tests/data/reference-margins.json, made with
benchmarks/make_reference_margins.py on the commit before the change."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = json.loads((ROOT / "tests" / "data" / "reference-margins.json").read_text())
FIELDS = ("eps_plus", "eps_minus", "r_plus", "r_minus", "delta_plus", "delta_minus")


@pytest.mark.parametrize("stem", sorted(REFERENCE))
def test_shipped_plan_matches_the_reference(solved, stem):
    ref, plan = REFERENCE[stem], solved[stem].plan
    assert plan.status == ref["status"]
    margins = plan.margins
    assert margins.knots == ref["margins"]["knots"]
    for field in FIELDS:
        assert margins.of(field) == pytest.approx(ref["margins"][field], abs=1e-9, nan_ok=False), field
        worst, expected = margins.worst[field], ref["margins"]["worst"][field]
        assert worst.knot == expected["knot"], field
        assert worst.value == pytest.approx(expected["value"], abs=1e-9), field
    assert margins.eps_cap_active == ref["margins"]["eps_cap_active"]
