"""Fixtures of the report tests: real solves (pivotspec.api.run) of shipped specs, once per module."""

from __future__ import annotations

from pathlib import Path

import pytest
from report_support import ROOT, solve


@pytest.fixture(scope="session")
def gear1_run(tmp_path_factory) -> Path:
    """A solved, certified run directory of the shipped specs/gear1-bilevel-mass.yaml (read-only:
    copy it before writing into it); one solve per test process."""
    return solve(ROOT / "specs/gear1-bilevel-mass.yaml", tmp_path_factory.mktemp("gear1"))


@pytest.fixture(scope="session")
def calibration_run(tmp_path_factory) -> Path:
    """A solved, certified run directory of specs/exec/gear2-bilevel-mass.yaml, a calibration plan of
    the replay controller, which it pivots as planned (benchmarks/calibrate_replay.py, docs/replay.md)."""
    return solve(ROOT / "specs/exec/gear2-bilevel-mass.yaml", tmp_path_factory.mktemp("gear2-exec"))


@pytest.fixture(scope="module")
def peg2_run(tmp_path_factory) -> Path:
    """A solved, certified peg2 mass-robust run directory."""
    return solve(ROOT / "specs/peg2-bilevel-mass.yaml", tmp_path_factory.mktemp("peg2"))
