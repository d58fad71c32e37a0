"""The two finger pairings of (5) converge to one margin as dt shrinks (docs/pairing-convergence.md).

Peg 2 robust to mass over the paper's 1.5 s, margins on t >= 0.1 s, built exactly as
benchmarks/pairing_convergence.py builds its cases: at the paper's dt = 0.1 s the implicit pairing
loses 0.126 N of eps+* (0.4175 against 0.5433 N); from dt = 0.05 s on the study measures the two
within 1e-9 N of each other (and of their fine-dt limit). Four real solves, about 1-2 s each.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from pivotspec.api import solve_spec
from pivotspec.check import certify_plan

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))
from pairing_convergence import base_spec, study_spec

#: the study's largest gap at dt <= 0.05 s on this case is below 1e-9 N; 1e-6 N is the checker's
#: margin tolerance scale, far below the 0.126 N gap at dt = 0.1 s
FINE_TOLERANCE = 1e-6


@pytest.fixture(scope="module")
def eps_plus():
    """eps+* [N] by (N, pairing), every plan certified."""
    out = {}
    for N in (15, 30):
        for pairing in ("implicit", "explicit"):
            plan = solve_spec(study_spec(base_spec("peg2", "mass"), N, pairing)).plan
            assert plan.status == "optimal"
            assert certify_plan(plan).verdict == "certified"
            assert plan.spec["task"]["finger_pairing"] == pairing
            out[N, pairing] = plan.margins.worst["eps_plus"].value
    return out


def test_same_time_window_at_both_dt():
    coarse, fine = (study_spec(base_spec("peg2", "mass"), N, "implicit") for N in (15, 30))
    assert coarse.task.horizon * coarse.task.dt == pytest.approx(fine.task.horizon * fine.task.dt)
    assert coarse.robustness.margin_knots.first * coarse.task.dt == pytest.approx(
        fine.robustness.margin_knots.first * fine.task.dt
    )


def test_pairings_agree_at_fine_dt(eps_plus):
    assert abs(eps_plus[30, "implicit"] - eps_plus[30, "explicit"]) < FINE_TOLERANCE


def test_pairings_disagree_at_the_papers_dt(eps_plus):
    gap = eps_plus[15, "explicit"] - eps_plus[15, "implicit"]
    assert gap > 0.1  # N; 1e5 times the fine-dt gap


def test_explicit_is_right_at_the_papers_dt(eps_plus):
    """explicit already has the fine-dt margin at dt = 0.1 s; implicit (the default) does not."""
    assert abs(eps_plus[15, "explicit"] - eps_plus[30, "explicit"]) < FINE_TOLERANCE
    assert eps_plus[30, "implicit"] - eps_plus[15, "implicit"] > 0.1
