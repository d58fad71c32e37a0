"""Interrupting the driver: SIGKILL part-way then rerun, and SIGINT part-way then rerun, sent to the
driver alone or, as Ctrl-C at a terminal does, to every process of its group.

Every variant ends with exactly one complete, certified run; those completed before the
interruption are not recomputed (their files' timestamps are unchanged); no process of the
interrupted batch survives it; no temporary directory is left behind.
"""

from __future__ import annotations

import os
import signal
import time

import pytest
from batch_support import (
    PEGS,
    batch,
    complete_runs,
    descendants,
    leftovers,
    running,
    start_batch,
    stop_session,
    summary,
    wait_for,
    wait_gone,
)


def _stamps(folder):
    return {d.name: [(f.name, f.stat().st_mtime_ns) for f in sorted(d.iterdir())] for d in complete_runs(folder)}


def _interrupt(out, sig, after: int, group: bool = False):
    """Start the peg batch, send `sig` to the driver (`group`: to its whole process group) once `after`
    runs are complete; return (exit code, stdout, stderr)."""
    proc = start_batch(*PEGS, "--out", out, "--workers", 2)
    try:
        wait_for(lambda: len(complete_runs(out)) >= after, 300, f"{after} complete runs")
        family = descendants(proc.pid)
        if group:
            os.killpg(proc.pid, sig)  # the batch's own session: the driver's pid is its group's id
        else:
            proc.send_signal(sig)
        stdout, stderr = proc.communicate(timeout=120)
        assert wait_gone(family, 60) == [], "processes of the interrupted batch still running"
    finally:
        stop_session(proc)
    return proc.returncode, stdout, stderr


def _finish(out, before):
    """Rerun: every variant certified, the runs completed before the interruption reused as they were."""
    result = batch(*PEGS, "--out", out, "--workers", 2)
    assert result.returncode == 0, result.stdout + result.stderr
    rows = summary(out)[1]["rows"]
    assert len(rows) == len(PEGS) and all(r["status"] == "optimal" and r["verdict"] == "certified" for r in rows)
    reused = {r["run"] for r in rows if r["reused"]}
    assert set(before) <= reused  # certified before: not recomputed
    after = _stamps(out)
    assert {k: after[k] for k in before} == before
    assert sorted(after) == sorted(r["run"] for r in rows)  # exactly one run directory per variant
    assert leftovers(out) == []


def test_sigkill_of_the_driver_then_rerun(tmp_path):
    out = tmp_path / "batch"
    code, _, _ = _interrupt(out, signal.SIGKILL, after=2)
    assert code == -signal.SIGKILL
    before = _stamps(out)
    assert 2 <= len(before) < len(PEGS)
    _finish(out, before)


@pytest.mark.parametrize("group", [False, True], ids=["driver", "process group"])
def test_sigint_writes_the_summary_so_far_then_rerun(tmp_path, group):
    out = tmp_path / "batch"
    code, stdout, stderr = _interrupt(out, signal.SIGINT, after=1, group=group)
    assert code == 130, stdout + stderr
    assert "interrupted" in stderr and "Traceback" not in stderr and "KeyboardInterrupt" not in stderr, stderr
    rows = summary(out)[1]["rows"]
    assert any(r["status"] == "not_run" for r in rows)
    done = {r["run"] for r in rows if r["verdict"] == "certified"}
    before = _stamps(out)
    assert done <= set(before) and len(done) >= 1
    assert leftovers(out) == []
    _finish(out, before)


def test_ctrl_c_at_a_terminal_while_the_workers_start(tmp_path):
    """SIGINT to the whole group as soon as a Dask worker process exists (it is still importing,
    before any preload runs): the driver exits 130 with its message, no worker prints a traceback."""
    proc = start_batch(*PEGS, "--out", tmp_path / "batch", "--workers", 2)
    try:
        wait_for(lambda: running(proc.pid, "multiprocessing.spawn"), 120, "a Dask worker process", poll=0.01)
        time.sleep(0.2)  # into its imports (Python's own start-up takes a few tens of ms)
        family = descendants(proc.pid)
        os.killpg(proc.pid, signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=120)
        assert wait_gone(family, 60) == [], "processes of the interrupted batch still running"
    finally:
        stop_session(proc)
    assert proc.returncode == 130, stdout + stderr
    assert "interrupted" in stderr and "Traceback" not in stderr and "KeyboardInterrupt" not in stderr, stderr


def test_the_interrupted_line_counts_the_variants_not_run():
    from pivotspec.cli.batch import interrupted_line

    rows = [{"status": "optimal"}, {"status": "not_run"}, {"status": "timeout"}, {"status": "not_run"}]
    assert interrupted_line(rows) == "2 of 4 variants not run; the same command finishes the batch"
    # a signal after the last variant ran: nothing is left to finish (it said "0 of 2 variants not run")
    assert interrupted_line(rows[:1] + rows[2:3]) == "all 2 variants had run; the summary is complete"
