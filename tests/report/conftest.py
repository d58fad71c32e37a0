"""Fixtures of the report tests: real solves (pivotspec.api.run) of shipped specs, once per module."""

from __future__ import annotations

from pathlib import Path

import pytest

from report_support import ROOT, solve


@pytest.fixture(scope="module")
def peg2_run(tmp_path_factory) -> Path:
    """A solved, certified peg2 mass-robust run directory."""
    return solve(ROOT / "specs/peg2-bilevel-mass.yaml", tmp_path_factory.mktemp("peg2"))
