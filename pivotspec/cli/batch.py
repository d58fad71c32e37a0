"""`pivotspec batch`: many specs and sweeps on Dask, resumable; a thin command over `pivotspec.batch`.

Imports stay inside the command: `pivotspec --help` must not pay for Dask or the solver stack.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from .console import EXIT_BAD_INPUT, EXIT_FAILED, err, out

EXIT_INTERRUPTED = 130  # the shell's code for a SIGINT


def batch_command(
    specs: Annotated[
        list[Path],
        typer.Argument(
            help="spec files or folders (a folder: its *.yaml files); sweeps run every variant", show_default=False
        ),
    ],
    out_dir: Annotated[
        Path, typer.Option("--out", "-o", help="batch folder: one run directory per variant, summary.csv, summary.json")
    ] = Path("runs/batch"),
    workers: Annotated[
        int | None,
        typer.Option("--workers", "-w", min=1, help="local worker processes, one thread each [default: one per core]"),
    ] = None,
    scheduler: Annotated[
        str | None, typer.Option("--scheduler", help="run on an existing Dask cluster, e.g. tcp://host:8786")
    ] = None,
    timeout: Annotated[
        float | None,
        typer.Option(
            "--timeout",
            min=0.001,
            help="seconds of compile-solve per spec (IPOPT's limit; a silent solver is killed later)",
        ),
    ] = None,
    force: Annotated[
        bool, typer.Option("--force", help="rerun every variant, even those with a complete, valid run")
    ] = False,
    dashboard: Annotated[
        bool, typer.Option("--dashboard", help="serve the local cluster's Dask dashboard on :8787")
    ] = False,
) -> None:
    """Run many specs and sweep variants on Dask workers; print the summary (exit 0 all certified, 1 some not, 2 bad input, 130 interrupted)."""  # noqa: E501 (Typer help: a line break would show in the Commands panel of `pivotspec --help`)
    from pivotspec.batch import BatchInputError, BatchInterrupted, run_batch, summary_table

    if scheduler is not None and workers is not None:
        err.print(
            "[bold red]error[/] --workers: sets the size of a local cluster; an existing one (--scheduler) has its "
            "own workers"
        )
        raise typer.Exit(EXIT_BAD_INPUT)
    try:
        result = run_batch(specs, out_dir, workers, scheduler, timeout, force, dashboard, console=err)
    except BatchInputError as exc:
        for line in exc.problems:
            err.print(f"[bold red]error[/] {escape(line)}")
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except BatchInterrupted as stop:
        out.print(summary_table(stop.result.rows, f"batch {escape(str(stop.result.folder))} (interrupted)"))
        err.print(f"[bold red]interrupted[/]: {interrupted_line(stop.result.rows)}")
        raise typer.Exit(EXIT_INTERRUPTED) from None
    out.print(summary_table(result.rows, f"batch {escape(str(result.folder))}"))
    reused = sum(bool(r.get("reused")) for r in result.rows)
    out.print(
        f"{result.certified} of {len(result.rows)} certified ({reused} reused); summary: "
        f"{escape(str(result.folder / 'summary.csv'))}, summary.json"
    )
    if not result.ok:
        raise typer.Exit(EXIT_FAILED)


def interrupted_line(rows: list[dict]) -> str:
    """What an interrupted batch says of its variants (the signal may come once the last one ran)."""
    left = sum(r["status"] == "not_run" for r in rows)
    if not left:
        return f"all {len(rows)} variants had run; the summary is complete"
    return f"{left} of {len(rows)} variants not run; the same command finishes the batch"
