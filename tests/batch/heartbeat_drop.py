"""`python heartbeat_drop.py local|existing`: a cluster whose scheduler drops each worker's first
heartbeat connection mid-request, as a scheduler that closes while its workers still heartbeat.

`local` is the batch's own cluster (`batch_client`); `existing` is a LocalCluster whose workers only
have pivotspec's preload, as `dask worker --preload pivotspec.batch.worker` on an existing cluster.
Prints how many heartbeats were dropped; the workers' log goes to stderr, as in a batch.
"""

from __future__ import annotations

import logging
import sys
import time
from contextlib import contextmanager


@contextmanager
def _existing():
    import dask
    from distributed import Client, LocalCluster

    with (
        dask.config.set({"distributed.worker.preload": ["pivotspec.batch.worker"]}),
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=logging.ERROR
        ) as cluster,
        Client(cluster, set_as_default=False) as client,
    ):
        yield client


def _clients(kind: str):
    from pivotspec.batch.cluster import batch_client

    return batch_client(2) if kind == "local" else _existing()


def main(kind: str) -> None:
    with _clients(kind) as client:
        scheduler = client.cluster.scheduler
        beat = scheduler.handlers["heartbeat_worker"]
        dropped = set()

        def drop_first(comm, **msg):
            if msg["address"] not in dropped:
                dropped.add(msg["address"])
                comm.abort()
                return None
            return beat(**msg)

        scheduler.handlers["heartbeat_worker"] = drop_first
        deadline = time.monotonic() + 60
        while len(dropped) < 2 and time.monotonic() < deadline:
            time.sleep(0.1)
        time.sleep(1.0)  # the workers' log records of the dropped heartbeats
        print(f"dropped {len(dropped)}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1])
