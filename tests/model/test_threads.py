"""Certifications are thread-safe (issue 8: a Dask worker with threads runs several at once)."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from pivotspec.api import solve_spec
from pivotspec.check import certify_plan
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def plans():
    """Two short-horizon plans (N = 15) of different kinds."""
    return [
        solve_spec(load_spec(ROOT / f"specs/{stem}.yaml")).plan for stem in ("peg2-bilevel-mass", "peg1-bilevel-com")
    ]


def test_eight_certifications_in_a_thread_pool_equal_the_sequential_ones(plans):
    jobs = [plans[i % 2] for i in range(8)]
    sequential = [certify_plan(p).model_dump() for p in jobs]
    with ThreadPoolExecutor(8) as pool:
        threaded = [c.model_dump() for c in pool.map(certify_plan, jobs)]
    assert all(c["verdict"] == "certified" for c in sequential)
    assert threaded == sequential  # every check, every LP outcome, to the last bit
