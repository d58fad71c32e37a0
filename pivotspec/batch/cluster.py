"""Where a batch runs: a `distributed.LocalCluster` of single-threaded worker processes, or an existing cluster.

Local workers get the BLAS/OpenMP thread limits through `distributed.nanny.pre-spawn-environ`,
which the nanny applies before it spawns the worker process (a limit set inside a task comes
too late: the libraries size their pools at import). Each worker then runs one task at a time
(`worker-saturation` 1.0), so the longest-first order of the submissions holds, and starts its
solver process as it starts (`pivotspec.batch.worker` as a preload).

Only the driver handles Ctrl-C. At a terminal it reaches every process of the group, and a local
worker stopped by it printed a KeyboardInterrupt traceback (while it starts, one from its imports),
so the local workers are born with SIGINT blocked: threads, and processes forked from them, inherit
the signal mask of the thread that starts them, and the cluster's threads start while the driver's
main thread blocks SIGINT (`_sigint_held`). The driver itself still gets it: at once through its
other threads, or as the block ends.
"""

from __future__ import annotations

import logging
import os
import signal
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from multiprocessing import resource_tracker

from .variants import BatchInputError
from .worker import LOCAL_WORKER, THREAD_LIMITS

CONNECT_TIMEOUT = 5.0  # s to reach a --scheduler and to see its first worker


def default_workers() -> int:
    """One worker per usable core (CPU affinity and cgroup quotas counted)."""
    from dask.system import CPU_COUNT

    return CPU_COUNT


def _scheduler_answers(scheduler: str) -> None:
    """BatchInputError unless a Dask scheduler at `scheduler` tells its identity within
    CONNECT_TIMEOUT. Client's own timeout does not bound the handshake: a port that accepts and
    never answers held it past 45 s, and another peer's bytes made it allocate 3 EiB."""
    import asyncio

    from distributed.core import rpc

    async def identity() -> dict:
        async with rpc(scheduler) as remote:
            return await asyncio.wait_for(remote.identity(), CONNECT_TIMEOUT)

    try:
        answer = asyncio.run(identity())
    except Exception as exc:  # noqa: BLE001 - whatever the peer did, it is no scheduler
        why = str(exc) or f"no answer within {CONNECT_TIMEOUT:g} s"
        raise BatchInputError(
            [f"--scheduler {scheduler}: no Dask scheduler answers there ({type(exc).__name__}: {why})"]
        ) from None
    if not isinstance(answer, dict) or answer.get("type") != "Scheduler":
        raise BatchInputError([f"--scheduler {scheduler}: what answers there is no Dask scheduler"])


@contextmanager
def batch_client(workers: int | None = None, scheduler: str | None = None, dashboard: bool = False) -> Iterator:
    """A Dask client on a new LocalCluster (`workers` processes) or on the cluster at `scheduler`."""
    import dask
    from distributed import Client, LocalCluster

    if scheduler is not None:
        _scheduler_answers(scheduler)
        try:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT, set_as_default=False)
        except (OSError, TimeoutError, ValueError) as exc:
            raise BatchInputError([f"--scheduler {scheduler}: no Dask scheduler answers there ({exc})"]) from None
        try:
            client.wait_for_workers(1, timeout=CONNECT_TIMEOUT)
        except TimeoutError:
            client.close()
            raise BatchInputError(
                [
                    (
                        f"--scheduler {scheduler}: the scheduler has no workers (start some with `dask worker "
                        f"{scheduler} --nthreads 1`)"
                    )
                ]
            ) from None
        try:
            yield client
        finally:
            client.close()
        return
    environ = {**dask.config.get("distributed.nanny.pre-spawn-environ"), **THREAD_LIMITS, LOCAL_WORKER: "1"}
    config = {
        "distributed.nanny.pre-spawn-environ": environ,
        "distributed.scheduler.worker-saturation": 1.0,
        "distributed.worker.preload": ["pivotspec.batch.worker"],  # each worker starts its solver process at once
    }
    cluster, environ = None, dict(os.environ)
    try:
        with _sigint_held(), dask.config.set(config), warnings.catch_warnings():
            # without a dashboard the scheduler still serves its health routes: on any free port, quietly
            warnings.filterwarnings("ignore", message="Port .* is already in use", category=UserWarning)
            cluster = LocalCluster(
                n_workers=workers or default_workers(), threads_per_worker=1, processes=True,
                dashboard_address=":8787" if dashboard else None, silence_logs=logging.ERROR,
            )  # fmt: skip
        with Client(cluster, set_as_default=False) as client:
            yield client
    finally:
        if cluster is not None:
            cluster.close()
        _restore_environ(environ)


def _restore_environ(environ: dict[str, str]) -> None:
    """The driver's environment as it was: Dask's nanny, which runs in the driver's process for a
    LocalCluster, applies `pre-spawn-environ` to os.environ before each spawn, and a Python caller
    (`ps.batch`) would keep the workers' thread limits (one BLAS thread, starts one at a time)."""
    for name in set(os.environ) - set(environ):
        del os.environ[name]
    os.environ.update(environ)


@contextmanager
def _sigint_held() -> Iterator[None]:
    """SIGINT blocked in this thread for the duration, so that the threads started meanwhile (and
    the processes they start) are born with it blocked; a SIGINT held back arrives as it ends."""
    # multiprocessing's resource tracker unblocks SIGINT in the thread that starts it: start it first
    resource_tracker.ensure_running()
    unblocked = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, unblocked)
