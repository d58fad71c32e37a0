"""Solved plans of the shipped specs, solved once per test session (each takes 1-10 s)."""

from __future__ import annotations

from pathlib import Path

import pytest

from pivotspec.api import solve_spec
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]


class Solutions:
    """Lazily solved specs, by file stem."""

    def __init__(self):
        self._cache = {}

    def __getitem__(self, stem: str):
        if stem not in self._cache:
            self._cache[stem] = solve_spec(load_spec(ROOT / "specs" / f"{stem}.yaml"))
        return self._cache[stem]


@pytest.fixture(scope="session")
def solved() -> Solutions:
    return Solutions()
