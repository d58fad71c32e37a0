"""Fixtures of the report tests: real solves (pivotspec.api.run) of shipped specs, once per module."""

from __future__ import annotations

from pathlib import Path

import pytest

from pivotspec.api import run
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]


def solve(spec_text_or_path, out: Path, name: str = "spec.yaml") -> Path:
    """Solve and check a spec (a shipped file, or YAML text extending one) into `out`; the run directory."""
    path = Path(spec_text_or_path) if not str(spec_text_or_path).lstrip().startswith("pivotspec:") else None
    if path is None:
        path = out / name
        path.write_text(spec_text_or_path)
    return run(load_spec(path), out=out / "runs").path


@pytest.fixture(scope="module")
def peg2_run(tmp_path_factory) -> Path:
    """A solved, certified peg2 mass-robust run directory."""
    return solve(ROOT / "specs/peg2-bilevel-mass.yaml", tmp_path_factory.mktemp("peg2"))
