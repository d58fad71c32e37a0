"""The 12 shipped specs give the plans they gave when the reference was made
(tests/data/reference-margins.json, benchmarks/make_reference_margins.py), per knot.

Since the selection stage (docs/selection.md) a plan is one isolated point, not whichever member of
the optimal set IPOPT lands on, so the reference compares what it stopped comparing before:
every knot's angle, finger position and forces, and every margin of every kind at every knot, each
to 1e-6 of its scale (1e-6 x (1 + its largest magnitude), SI). The objective the starts are ranked
by (`multistart.score`: t+ + alpha t- of the planned kind, or minus the tracking cost (13a) of a
benchmark plan) must not be worse (relative 1e-6).

The reference was made on 2026-12-22 with canonical plans; the one before (selection-free plans)
is compared against it in docs/selection.md: every worst margin equal to 1e-6 or better.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from canonical_support import FIELDS, MARGINS

from pivotspec.pipeline.multistart import score

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = json.loads((ROOT / "tests" / "data" / "reference-margins.json").read_text())


def _array(values) -> np.ndarray:
    return np.asarray([np.nan if v is None else v for v in values], dtype=float)


@pytest.mark.parametrize("stem", sorted(REFERENCE))
def test_shipped_plan_matches_the_reference(solved, stem):
    ref, plan = REFERENCE[stem], solved[stem].plan
    assert plan.status == ref["status"]
    assert plan.margins.knots == ref["margins"]["knots"]
    got, want = score(plan), ref["score"]
    assert got >= want - 1e-6 * abs(want)  # never worse
    quantities = {f: (_array(getattr(plan.knots, f)), _array(ref["knots"][f])) for f in FIELDS}
    quantities |= {f: (_array(plan.margins.of(f)), _array(ref["margins"][f])) for f in MARGINS}
    moved = {
        f: float(np.nanmax(np.abs(a - b)) / (1e-6 * (1.0 + np.nanmax(np.abs(b))))) for f, (a, b) in quantities.items()
    }
    assert max(moved.values()) <= 1.0, moved
