"""Fixtures of the replay tests: plans solved once per session (real IPOPT).

The tests that need the part to pivot replay a calibration plan (specs/exec/gear2-bilevel-mass.yaml,
benchmarks/calibrate_replay.py), which both fingers pivot as planned with the shipped profile; the
gear-1 plans are the study's, which the calibrated controller does not pivot at 140 g (docs/replay.md)."""

from __future__ import annotations

import fcntl
import os
import shutil
from pathlib import Path

import pytest

from pivotspec.replay import load_replay_profile, load_run

REPO = Path(__file__).resolve().parents[2]
SPEC = REPO / "specs" / "gear1-bilevel-mass.yaml"


def _solve_once(tmp_path_factory, spec: Path = SPEC, selection: str | None = None) -> Path:
    """Compile-solve-check `spec` once (with `robustness.selection` set to `selection`, if given),
    also under pytest-xdist (first worker solves, the others wait)."""
    from pivotspec.api import run
    from pivotspec.spec import load_spec

    shared = os.environ.get("PYTEST_XDIST_WORKER")
    root = tmp_path_factory.getbasetemp().parent if shared else tmp_path_factory.getbasetemp()
    out = (
        root
        / "replay-runs"
        / (spec.relative_to(REPO).with_suffix("").as_posix().replace("/", "-") + (f"-{selection}" if selection else ""))
    )
    out.mkdir(parents=True, exist_ok=True)
    with open(out.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        done = sorted(out.glob("*/plan.json"))
        if not done:
            loaded = load_spec(spec)
            if selection:
                loaded = loaded.model_copy(
                    update={"robustness": loaded.robustness.model_copy(update={"selection": selection})}
                )
            result = run(loaded, out=out)
            assert result.certificate is not None and result.certificate.verdict == "certified"
            return result.path
    return done[0].parent


@pytest.fixture(scope="session")
def gear1_dir(tmp_path_factory) -> Path:
    """The certified run directory of specs/gear1-bilevel-mass.yaml (read-only: copy before writing)."""
    return _solve_once(tmp_path_factory)


@pytest.fixture
def gear1_copy(gear1_dir, tmp_path) -> Path:
    """A private copy of the run directory, for tests that write trials.json or edit the certificate."""
    dest = tmp_path / gear1_dir.name
    shutil.copytree(gear1_dir, dest)
    return dest


@pytest.fixture(scope="session")
def gear1_run(gear1_dir):
    return load_run(gear1_dir)


@pytest.fixture(scope="session")
def gear1_exec_dir(tmp_path_factory) -> Path:
    """The certified run directory of specs/exec/gear1-bilevel-mass.yaml, the plan with the execution
    limits (read-only: copy before writing)."""
    return _solve_once(tmp_path_factory, REPO / "specs" / "exec" / "gear1-bilevel-mass.yaml")


@pytest.fixture(scope="session")
def gear1_exec_run(gear1_exec_dir):
    return load_run(gear1_exec_dir)


@pytest.fixture(scope="session")
def calibration_dir(tmp_path_factory) -> Path:
    """The certified run directory of specs/exec/gear2-bilevel-mass.yaml, a calibration plan of the
    controller (benchmarks/calibrate_replay.py): both fingers pivot it as planned with the shipped
    default profile (read-only: copy before writing)."""
    return _solve_once(tmp_path_factory, REPO / "specs" / "exec" / "gear2-bilevel-mass.yaml")


@pytest.fixture(scope="session")
def calibration_run(calibration_dir):
    return load_run(calibration_dir)


@pytest.fixture(scope="session")
def profile():
    return load_replay_profile("default")
