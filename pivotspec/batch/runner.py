"""`run_batch`: every variant through the pipeline on Dask workers, resumable, then the summary.

The driver only validates, submits and collects: specs are solved and run directories read in
the workers' solver processes. Runs are written atomically (`rundir.write_run`), so whatever stops the
batch (SIGINT, SIGKILL of the driver or of a worker) leaves complete runs and at most temporary
directories, which the next batch removes before it starts; a rerun reuses every complete, valid
run (re-read, not trusted by name) and runs the rest.
"""

from __future__ import annotations

import fcntl
import signal
import time
from collections.abc import Callable
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from pivotspec.interrupt import Interrupted
from pivotspec.rundir import remove_leftovers

from .cluster import batch_client, default_workers
from .runs import reusable, run_result
from .summary import ERROR, KILLED, NOT_RUN, columns, failure, variant_row, write_summary
from .variants import BatchInputError, Variant, check_writable, load_variants
from .worker import run_variant

LOCK_FILE = ".batch.lock"
POLL = 0.5  # s between progress refreshes


@dataclass
class BatchResult:
    """What a batch produced: one row per variant (input order), the columns, the summary files."""

    folder: Path
    rows: list[dict]
    columns: list[str]
    interrupted: bool = False

    @property
    def ok(self) -> bool:
        """Every variant solved and certified."""
        return self.certified == len(self.rows)

    @property
    def certified(self) -> int:
        """How many variants are solved and certified."""
        return sum(_certified(r) for r in self.rows)


class BatchInterrupted(Exception):
    """SIGINT/SIGTERM stopped the batch; `result` holds the rows, unfinished ones `not_run`."""

    def __init__(self, result: BatchResult):
        self.result = result
        super().__init__("batch interrupted")


@contextmanager
def _locked(folder: Path):
    """One batch at a time per folder (the lock goes with the process, even on SIGKILL)."""
    with open(folder / LOCK_FILE, "w") as fh:
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise BatchInputError([f"--out {folder}: another batch is running in this folder"]) from None
        yield


@contextmanager
def _sigterm_interrupts():
    """SIGTERM (a cluster's job scheduler stopping the driver) ends the batch like Ctrl-C."""

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _future_result(future) -> dict:
    """A finished future's row result; a worker that kept dying or an exception becomes a row."""
    from distributed import KilledWorker

    try:
        return future.result()
    except KilledWorker as exc:
        return failure(KILLED, f"its worker died every time it ran it ({exc})")
    except Exception as exc:  # noqa: BLE001 - any other failure of one variant is its row, the batch goes on
        return failure(ERROR, f"{type(exc).__name__}: {exc}")


def _progress(console: Console) -> Progress:
    return Progress(
        TextColumn("[bold]batch"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn(
            "[green]{task.fields[certified]} certified[/] [red]{task.fields[failed]} failed[/] "
            "{task.fields[running]} running"
        ),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        console=console,
        transient=False,
    )


def _run(
    client, variants: list[Variant], out: Path, time_limit: float | None, results: dict, on_progress: Callable
) -> None:
    """Submit every variant (longest first) and put each result into `results` as it finishes."""
    from distributed import as_completed

    futures = {}
    for v in variants:
        # only a sweep's variants can share a compiled Planner (pivotspec.batch.resolve)
        request = {
            "spec": v.spec.model_dump(mode="json"),
            "profile": v.profile,
            "out": str(out),
            "key": v.key,
            "sweep": bool(v.swept),
        }
        futures[
            client.submit(run_variant, request, time_limit, key=f"pivotspec-{v.key}", priority=v.cost(), pure=False)
        ] = v
    finished = as_completed(futures, loop=client.loop)
    try:
        while not finished.is_empty():
            for future in finished.next_batch(block=False) if finished.has_ready() else ():
                results[futures.pop(future).key] = _future_result(future)
                # let Dask forget it: a result still referenced is recomputed when its worker dies
                future.release()
            on_progress(sum(len(keys) for keys in client.processing().values()))
            time.sleep(POLL)
    finally:
        client.cancel(list(futures))


def _reused(variants: list[Variant], out: Path) -> dict[str, dict]:
    """Results of the variants whose run directory is complete and valid (re-read, see `runs.reusable`)."""
    found = {}
    for v in variants:
        run = reusable(out / v.key, v.spec)
        if run is not None:
            found[v.key] = {**run_result(run), "reused": True}
    return found


def run_batch(
    paths: list[Path],
    out: Path,
    workers: int | None = None,
    scheduler: str | None = None,
    timeout: float | None = None,
    force: bool = False,
    dashboard: bool = False,
    console: Console | None = None,
) -> BatchResult:
    """Run every variant of `paths` into the batch folder `out`; write summary.csv and summary.json.

    Complete, valid runs are reused unless `force`. Raises `BatchInputError` (nothing written)
    for bad specs, an unusable `out` or an unreachable scheduler, and `BatchInterrupted` (summary
    written, unfinished rows `not_run`) on SIGINT/SIGTERM.
    """
    console = console or Console(stderr=True)
    variants, notes = load_variants(paths)
    for note in notes:
        console.print(f"note: {note}", markup=False)
    out = out.resolve()
    check_writable(out)
    results = {} if force else _reused(variants, out)
    todo = [v for v in variants if v.key not in results]
    interrupted = False
    with _cluster(todo, workers, scheduler, dashboard) as client:
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:  # what check_writable cannot foresee: root, to whom os.access says /proc is writable
            raise BatchInputError([f"--out {out}: cannot create it ({exc.strerror or exc})"]) from None
        with _locked(out), _sigterm_interrupts(), _progress(console) as progress:
            task = progress.add_task("batch", total=len(variants), certified=0, failed=0, running=0)

            def on_progress(running: int) -> None:
                good = sum(_certified(r) for r in results.values())
                progress.update(
                    task, completed=len(results), certified=good, failed=len(results) - good, running=running
                )

            on_progress(0)
            for v in variants:
                remove_leftovers(out / v.key)
            try:
                if todo:
                    _run(client, todo, out, timeout, results, on_progress)
            except (KeyboardInterrupt, Interrupted):  # Interrupted: the `pivotspec` script's own SIGINT handler
                interrupted = True
    if interrupted:  # a run may have finished on disk after the last result was collected
        results |= {
            k: {**r, "reused": False} for k, r in _reused([v for v in variants if v.key not in results], out).items()
        }
    rows = [
        variant_row(v, results.get(v.key) or failure(NOT_RUN, "batch interrupted before it finished"), Path.cwd())
        for v in variants
    ]
    cols = columns(variants)
    write_summary(out, rows, cols)
    result = BatchResult(out, rows, cols, interrupted)
    if interrupted:
        raise BatchInterrupted(result)
    return result


def _certified(row: dict) -> bool:
    return row["status"] == "optimal" and row["verdict"] == "certified"


@contextmanager
def _cluster(todo: list[Variant], workers: int | None, scheduler: str | None, dashboard: bool):
    """The batch's Dask client; none when nothing is left to run on a local cluster. A local
    cluster has no more workers than variants to run: each is a process with its solver process
    (75 + 169 MiB at their peak for gear1-bilevel-mass), so `--workers 500` for 2 variants started
    500 of them."""
    if not todo and scheduler is None:
        yield None
        return
    if scheduler is None:
        workers = min(workers or default_workers(), len(todo))
    with batch_client(workers, scheduler, dashboard) as client:
        yield client
