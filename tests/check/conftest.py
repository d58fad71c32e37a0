"""Fixtures of the certificate tests: the solver profile (ONE place) and solved shipped plans."""

from __future__ import annotations

import fcntl
import json
import os

import pytest
from check_support import SHIPPED, solve_all

from pivotspec.check import Certificate
from pivotspec.model import Plan
from pivotspec.solve import load_profile


@pytest.fixture(scope="session")
def profile():
    """The solver profile every test solve uses: the shipped specs' own (spec field `solver`)."""
    return load_profile("pivoting")


def _solved_once(profile, tmp_path_factory) -> dict[str, tuple[str, str]]:
    """Solve (and certify) the shipped specs once per session, also under pytest-xdist: the first
    worker solves, the others wait on a lock and read its results (the xdist documentation's recipe)."""
    if not os.environ.get("PYTEST_XDIST_WORKER"):
        return solve_all(SHIPPED, profile)
    root = tmp_path_factory.getbasetemp().parent  # shared by the workers of this session only
    cache = root / "check-shipped.json"
    with open(root / "check-shipped.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not cache.exists():
            cache.write_text(json.dumps(solve_all(SHIPPED, profile)))
    return json.loads(cache.read_text())


@pytest.fixture(scope="session")
def shipped(profile, tmp_path_factory) -> dict[str, tuple[Plan, Certificate]]:
    """Spec name -> (plan, its certificate) for all 12 shipped specs, each solved once per session."""
    done = _solved_once(profile, tmp_path_factory)
    return {name: (Plan.model_validate_json(p), Certificate.model_validate_json(c)) for name, (p, c) in done.items()}


@pytest.fixture(scope="session")
def peg_plans(shipped) -> dict[str, Plan]:
    """The short-horizon (N = 15) plans, cheap to re-certify after tampering."""
    return {name: plan for name, (plan, _) in shipped.items() if name.startswith("peg")}
