"""A local cluster has no more workers than variants to run: `--workers 6` for one spec starts one
worker and one solver process, not six (a pair peaks at 75 + 169 MiB on gear1-bilevel-mass)."""

from __future__ import annotations

import time

from batch_support import SPECS, solver_processes, start_batch, stop_session


def test_no_more_workers_than_variants(tmp_path):
    proc = start_batch(SPECS / "peg1-benchmark.yaml", "--out", tmp_path / "batch", "--workers", 6)
    most_solvers = 0
    try:
        while proc.poll() is None:
            most_solvers = max(most_solvers, len(solver_processes(proc.pid)))
            time.sleep(0.05)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        stop_session(proc)
    assert proc.returncode == 0, stdout + stderr
    assert most_solvers == 1, most_solvers
