"""A plan does not depend on how many threads OpenBLAS uses (the core count, or the
OPENBLAS_NUM_THREADS a Dask worker sets), and no longer needs IPOPT's BLAS pinned to one thread.

Before canonical plans (docs/selection.md) gear-2 bilevel-com reached r-* 1.355525 mm with 2
threads and 1.354957 mm with 1, and IPOPT's BLAS was pinned to one thread. The selected plan is an
isolated, tightly converged point: the pin is gone, and one and two threads give the same plan, per
knot, to 1e-6 of each quantity's scale (measured: bit for bit on gear2-bilevel-com, gear1-bilevel-mass,
peg1-bilevel-com and exec/peg1-bilevel-com)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from canonical_support import ROOT, moved

SCRIPT = """
import ctypes, json, os, sys
from pathlib import Path
import casadi as ca
sys.path.insert(0, {support!r})
from canonical_support import plan_arrays
from pivotspec.api import solve_spec
from pivotspec.spec import load_spec
plan = solve_spec(load_spec({spec!r})).plan
threads = None  # how many threads the OpenBLAS IPOPT used would run (casadi's bundled copy)
for path in sorted(Path(ca.__file__).parent.glob("libcasadi-tp-openblas.so*")):
    try:
        threads = ctypes.CDLL(str(path), mode=os.RTLD_NOLOAD | os.RTLD_LAZY).openblas_get_num_threads()
        break
    except OSError:
        continue
print(json.dumps({{"threads": threads, "plan": {{k: v.tolist() for k, v in plan_arrays(plan).items()}}}}))
"""


def _solve(threads: int, spec: str) -> tuple[int, dict]:
    code = SCRIPT.format(support=str(ROOT / "tests" / "compile"), spec=str(ROOT / "specs" / spec))
    env = {**os.environ, "OPENBLAS_NUM_THREADS": str(threads)}
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    out = json.loads(done.stdout.strip().splitlines()[-1])
    return out["threads"], {k: np.asarray(v, dtype=float) for k, v in out["plan"].items()}


@pytest.mark.parametrize("spec", ["gear2-bilevel-com.yaml", "peg1-bilevel-com.yaml"])
def test_the_plan_is_the_same_whatever_the_blas_thread_count(spec):
    if len(os.sched_getaffinity(0)) < 2:
        pytest.skip("OpenBLAS caps its threads at the core count: one core cannot run two")
    (one_threads, one), (two_threads, two) = _solve(1, spec), _solve(2, spec)
    assert (one_threads, two_threads) == (1, 2)  # OpenBLAS really ran with that many threads: no pin
    change = moved(one, two)
    assert max(change.values()) <= 1.0, change
