"""Killed and hung processes, one worker, six peg variants in sequence:

1. the solver process is SIGKILLed while it runs a spec: that spec's row is `killed`, the next
   spec gets a new solver process;
2. the solver process is SIGSTOPped (IPOPT that never returns): the worker kills it when the
   spec's time is up, the row is `timeout`;
3. the Dask worker process itself is SIGKILLed: its solver dies with it, the nanny restarts the
   worker, Dask reruns the task and the spec is certified (nothing lost).
"""

from __future__ import annotations

import signal
import time

import psutil
from batch_support import SPECS, busy, complete_runs, solver_processes, start_batch, stop_session, summary, wait_for

from pivotspec.batch.worker import THREAD_LIMITS, kill_after

TIMEOUT = 20  # s of compile-solve per spec: a peg bilevel spec needs ~2 s (well under 20 also on a loaded machine)


def _busy_solver(driver: int, not_in: set[int]) -> psutil.Process:
    """The driver's (one) solver process once it is new and running a spec."""

    def find():
        procs = [p for p in solver_processes(driver) if p.pid not in not_in]
        return procs[0] if len(procs) == 1 and busy(procs[0]) else None

    return wait_for(find, 240, "a new solver process running a spec")


def test_killed_solver_hung_solver_and_killed_worker(tmp_path):
    spec = tmp_path / "peg1-masses.yaml"
    spec.write_text(
        f"pivotspec: 1\nextends: {SPECS / 'peg1-bilevel-mass.yaml'}\nname: peg1-masses\n"
        # the paper's profile solves every variant afresh (no Planner re-solve, docs/batch.md): each
        # takes seconds, so a signal lands while the solver runs a spec, not after it wrote its run
        "solver: paper\n"
        "sweep: {object.mass: [40 g, 42 g, 44 g, 46 g, 48 g, 50 g]}\n"
    )
    out = tmp_path / "batch"
    proc = start_batch(spec, "--out", out, "--workers", 1, "--timeout", TIMEOUT)
    try:
        seen: set[int] = set()

        wait_for(lambda: len(complete_runs(out)) >= 1, 240, "the first run")
        victim = _busy_solver(proc.pid, seen)
        seen.add(victim.pid)
        # BLAS/OpenMP pools of one thread, set before the worker and its solver process started
        for p in (victim, victim.parent()):
            assert {k: p.environ().get(k) for k in THREAD_LIMITS} == THREAD_LIMITS
        victim.send_signal(signal.SIGKILL)

        wait_for(lambda: len(complete_runs(out)) >= 2, 240, "a run by the new solver process")
        hung = _busy_solver(proc.pid, seen)
        seen.add(hung.pid)
        hung.send_signal(signal.SIGSTOP)
        stopped_at = time.monotonic()
        wait_for(
            lambda: not hung.is_running() or hung.status() == psutil.STATUS_ZOMBIE,
            kill_after(TIMEOUT) + 60,
            "the hung solver to be killed",
        )
        assert time.monotonic() - stopped_at <= kill_after(TIMEOUT) + 5

        wait_for(lambda: len(complete_runs(out)) >= 3, 240, "a run after the time-out")
        solver = _busy_solver(proc.pid, seen)
        seen.add(solver.pid)
        worker = solver.parent()
        worker.send_signal(signal.SIGKILL)
        psutil.wait_procs([solver], timeout=10)
        assert not solver.is_running() or solver.status() == psutil.STATUS_ZOMBIE, (
            "a solver process dies with its worker"
        )

        stdout, stderr = proc.communicate(timeout=600)
        assert proc.returncode == 1, stdout + stderr
    finally:
        stop_session(proc)
    rows = summary(out)[1]["rows"]
    statuses = sorted(r["status"] for r in rows)
    assert statuses == ["killed", "optimal", "optimal", "optimal", "optimal", "timeout"], rows
    killed = next(r for r in rows if r["status"] == "killed")
    assert killed["reason"] == "solver process killed by SIGKILL while running this spec"
    timeout = next(r for r in rows if r["status"] == "timeout")
    assert timeout["reason"].startswith(f"no result after {kill_after(TIMEOUT):.3g} s; solver process killed")
    assert all(r["verdict"] == "certified" for r in rows if r["status"] == "optimal")
    assert len(complete_runs(out)) == 4  # the killed and the timed-out spec left no run directory
