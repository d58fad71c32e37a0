"""A plan does not depend on how many threads OpenBLAS would use (the core count, or the
OPENBLAS_NUM_THREADS a Dask worker sets): IPOPT's BLAS runs on one thread (engines.one_blas_thread).
gear-2 bilevel-com is the shipped spec whose plan changed with the thread count (r-* 1.355525 mm
with 2, 1.354957 mm with 1) before the pin."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = """
from pivotspec.api import solve_spec
from pivotspec.solve.engines import one_blas_thread
from pivotspec.spec import load_spec
plan = solve_spec(load_spec("specs/gear2-bilevel-com.yaml")).plan
print(one_blas_thread(), plan.margins.model_dump_json())
"""


def _solve(threads: int) -> tuple[str, str]:
    env = {**os.environ, "OPENBLAS_NUM_THREADS": str(threads)}
    done = subprocess.run([sys.executable, "-c", SCRIPT], cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    before, margins = done.stdout.strip().split(" ", 1)
    return before, margins


def test_the_plan_is_the_same_whatever_the_blas_thread_count():
    if len(os.sched_getaffinity(0)) < 2:
        pytest.skip("OpenBLAS caps its threads at the core count: one core cannot run two")
    one, two = _solve(1), _solve(2)
    assert two[0] == "2" and one[0] == "1"  # OpenBLAS was set up with that many threads before the pin
    assert one[1] == two[1]  # every margin at every knot, byte for byte
