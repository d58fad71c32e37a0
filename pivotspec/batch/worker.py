"""The task a Dask worker runs for one variant: hand it to the worker's solver process, within a time limit.

Each worker process keeps one solver process (`pivotspec.batch.solver`) warm across specs. A spec
gets `--timeout` seconds of compile-solve (IPOPT's own wall-time limit, which ends the solve with
status `time_limit`); if no answer has come by `kill_after(timeout)` (IPOPT not returning, a check that
hangs), the solver process is killed, the row says `timeout`, and the next spec starts a new one.
A solver process that dies (a crash, the OOM killer) gives a `killed` row the same way.
"""

from __future__ import annotations

import json
import logging
import os
import select
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

from .summary import ERROR, KILLED, TIMEOUT, failure

# BLAS/OpenMP pools of one thread: a worker is one core; set before the solver process starts
THREAD_LIMITS = {
    "OMP_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "VECLIB_MAXIMUM_THREADS": "1",
    "NUMEXPR_NUM_THREADS": "1",
    # a multi-start profile's starts run one after the other (pivotspec.pipeline.multistart)
    "PIVOTSPEC_START_WORKERS": "1",
}
LOCAL_WORKER = "PIVOTSPEC_LOCAL_WORKER"  # set for the workers of the driver's own LocalCluster
READY_LIMIT = 120.0  # s for a new solver process to import pivotspec's solver stack


def kill_after(time_limit: float | None) -> float | None:
    """When a silent solver process is killed: the time limit, plus a minute for the check and write
    of a plan stopped at its limit (a gear plan's check takes 5-10 s, several times that on a loaded
    machine), plus a quarter of the limit for an IPOPT stage that started just before the limit
    (it gets the whole limit again)."""
    return None if time_limit is None else time_limit + 60.0 + time_limit / 4


# The parent-death signal fires when the *thread* that started the child ends: start solver
# processes from one thread that lives as long as the worker process.
_SPAWNER = ThreadPoolExecutor(max_workers=1, thread_name_prefix="pivotspec-solver-spawner")


class SolverGone(Exception):
    """The solver process did not answer: `result` is the variant's row result (timeout, killed)."""

    def __init__(self, result: dict):
        self.result = result
        super().__init__(result["reason"])


class SolverProcess:
    """One warm `pivotspec.batch.solver` process and its JSON-lines pipe."""

    def __init__(self):
        cmd = [sys.executable, "-m", "pivotspec.batch.solver", str(os.getpid())]
        env = {**os.environ, **THREAD_LIMITS}
        self.proc = _SPAWNER.submit(
            subprocess.Popen, cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, env=env
        ).result()
        self._buffer = b""
        self._ready = False

    def _wait_ready(self) -> None:
        """Wait for the new process's imports (its first line) at most READY_LIMIT seconds."""
        try:
            self._read_line(
                time.monotonic() + READY_LIMIT,
                f"solver process not ready after {READY_LIMIT:g} s; killed",
                "while starting",
            )
        except SolverGone:
            self.kill()
            raise
        self._ready = True

    def alive(self) -> bool:
        return self.proc.poll() is None

    def kill(self) -> None:
        self.proc.kill()
        self.proc.wait()

    def _lost(self, what: str) -> SolverGone:
        code = self.proc.wait()
        how = f"killed by {signal.Signals(-code).name}" if code < 0 else f"exited with code {code}"
        return SolverGone(failure(KILLED, f"solver process {how} {what}"))

    def _read_line(self, deadline: float | None, late: str, when: str) -> str:
        """The next reply line; SolverGone(timeout: `late`) after `deadline`, SolverGone(killed ... `when`) on EOF."""
        assert self.proc.stdout is not None  # Popen(stdout=PIPE)
        fd = self.proc.stdout.fileno()
        while b"\n" not in self._buffer:
            wait = None if deadline is None else max(deadline - time.monotonic(), 0.0)
            if wait == 0.0:
                self.kill()
                raise SolverGone(failure(TIMEOUT, late))
            if not select.select([fd], [], [], wait)[0]:
                continue
            chunk = os.read(fd, 1 << 16)
            if not chunk:
                raise self._lost(when)
            self._buffer += chunk
        line, _, self._buffer = self._buffer.partition(b"\n")
        return line.decode()

    def ask(self, request: dict, limit: float | None) -> dict:
        """Send one request and wait for its reply at most `limit` seconds."""
        if not self._ready:
            self._wait_ready()
        assert self.proc.stdin is not None  # Popen(stdin=PIPE)
        try:
            self.proc.stdin.write((json.dumps(request) + "\n").encode())
            self.proc.stdin.flush()
        except BrokenPipeError:
            raise self._lost("before this spec reached it") from None
        if limit is None:
            return json.loads(self._read_line(None, "", "while running this spec"))
        late = f"no result after {limit:.3g} s; solver process killed (IPOPT did not stop at its own limit)"
        return json.loads(self._read_line(time.monotonic() + limit, late, "while running this spec"))


_solver: SolverProcess | None = None


class _DriverGone(logging.Filter):
    """Drops a local worker's "Failed to communicate with scheduler during heartbeat" record (an ERROR
    with a traceback). A local cluster's scheduler lives in the driver, so its heartbeats fail only as
    the driver ends (Ctrl-C, SIGTERM), which the driver reports itself; a worker still heartbeating
    while the scheduler closed printed a traceback under the driver's "interrupted" line."""

    def filter(self, record: logging.LogRecord) -> bool:
        lost = bool(record.exc_info and isinstance(record.exc_info[1], OSError))  # a connection lost
        return not (lost and str(record.msg).startswith("Failed to communicate with scheduler"))


def dask_setup(worker) -> None:
    """Dask preload hook (`--preload pivotspec.batch.worker`): start the worker's solver process as
    the worker starts, so its imports overlap the cluster's start instead of delaying the first spec.
    On the driver's own cluster (LOCAL_WORKER set), also keep the driver's ending out of the log; a
    worker of an existing cluster keeps reporting a scheduler it cannot reach."""
    global _solver
    if os.environ.get(LOCAL_WORKER):
        logging.getLogger("distributed.worker").addFilter(_DriverGone())
    _solver = SolverProcess()


def run_variant(request: dict, time_limit: float | None) -> dict:
    """The Dask task of one variant: its row's result columns (a run's, or timeout/killed/error)."""
    global _solver
    try:
        if _solver is None or not _solver.alive():
            _solver = SolverProcess()
        return _solver.ask({**request, "time_limit": time_limit}, kill_after(time_limit))
    except SolverGone as gone:
        _solver = None
        return gone.result
    except OSError as exc:  # no process could be started
        _solver = None
        return failure(ERROR, f"cannot start a solver process: {exc}")
