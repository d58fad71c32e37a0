"""The same batch on an existing cluster: `dask scheduler` + `dask worker --nthreads 1` started here on
127.0.0.1 give the same summary as the local cluster; `--force` recomputes every run."""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
from pathlib import Path

import pytest
from batch_support import PEGS, batch, complete_runs, leftovers, summary, wait_for

from pivotspec.batch.worker import THREAD_LIMITS

VARYING = ("solve_time [s]", "worker_time [s]", "reused")  # what two runs of one batch may differ in
DASK = str(Path(sys.executable).with_name("dask"))


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _answers(port: int) -> bool:
    with socket.socket() as s:
        return s.connect_ex(("127.0.0.1", port)) == 0


@pytest.fixture
def cluster(tmp_path):
    """A scheduler and two single-threaded workers on 127.0.0.1; stopped by their pids afterwards."""
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = {
        k: v for k, v in os.environ.items() if k not in THREAD_LIMITS
    }  # the solver processes must set them themselves
    # SIM115: the cluster's processes write it until the teardown closes it
    logs = open(tmp_path / "cluster.log", "w")  # noqa: SIM115
    common = {"cwd": tmp_path, "env": env, "stdout": logs, "stderr": subprocess.STDOUT}
    procs = [
        subprocess.Popen([DASK, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"], **common)
    ]
    try:
        wait_for(lambda: _answers(port), 60, "the scheduler", poll=0.2)
        for _ in range(2):
            procs.append(
                subprocess.Popen(
                    [DASK, "worker", address, "--nthreads", "1", "--host", "127.0.0.1", "--no-dashboard"], **common
                )
            )
        yield address
    finally:
        for proc in reversed(procs):
            proc.send_signal(signal.SIGTERM)
        for proc in procs:
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        logs.close()


def _table(folder: Path) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in VARYING} for r in summary(folder)[1]["rows"]]


def test_scheduler_gives_the_local_summary_and_force_recomputes(tmp_path, cluster):
    local = tmp_path / "local"
    result = batch(*PEGS, "--out", local, "--workers", 2)
    assert result.returncode == 0, result.stdout + result.stderr

    remote = tmp_path / "remote"
    shutil.copytree(local, remote)
    stamps = {d.name: (d / "plan.json").stat().st_mtime_ns for d in complete_runs(remote)}
    result = batch(*PEGS, "--out", remote, "--scheduler", cluster, "--force")
    assert result.returncode == 0, result.stdout + result.stderr
    assert _table(remote) == _table(local)
    rows = summary(remote)[1]["rows"]
    assert all(r["reused"] is False and r["verdict"] == "certified" for r in rows)
    assert all((remote / name / "plan.json").stat().st_mtime_ns != t for name, t in stamps.items())  # recomputed
    assert leftovers(remote) == []


def test_workers_and_scheduler_together_is_bad_input(tmp_path):
    out = tmp_path / "out"
    result = batch(PEGS[0], "--out", out, "--scheduler", "tcp://127.0.0.1:1", "--workers", 2)
    assert result.returncode == 2 and "--workers" in result.stderr and not out.exists()
