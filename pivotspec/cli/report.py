"""`pivotspec report RUN_OR_BATCH_DIR [--format png|svg|pdf]`: figures, report.md and report.html."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from .console import EXIT_BAD_INPUT, err, out


def report_command(
    folder: Annotated[
        Path,
        typer.Argument(
            help="a run directory (holds plan.json) or a batch folder (summary.json or run directories)",
            show_default=False,
        ),
    ],
    fmt: Annotated[str, typer.Option("--format", "-f", help="figure format: png, svg or pdf")] = "png",
    trial: Annotated[
        int | None,
        typer.Option(
            "--trial", help="seed of the replay trial to draw (default: the first as planned, else the first pivoted)"
        ),
    ] = None,
) -> None:
    """Draw a run or a batch from its files alone (no re-solve): figures, report.md, self-contained report.html (exit 0, 2 unreadable input)."""  # noqa: E501 (Typer help: a line break would show in the Commands panel of `pivotspec --help`)
    from pivotspec.report import ReportInputError, write_report  # matplotlib loads here, not for --help

    try:
        report = write_report(folder, fmt, trial)
    except ReportInputError as exc:
        for problem in exc.problems:
            err.print(f"[bold red]error[/] {escape(exc.where)}: {escape(problem)}")
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except OSError as exc:
        err.print(f"[bold red]error[/] cannot write into {escape(str(folder))}: {escape(exc.strerror or str(exc))}")
        raise typer.Exit(EXIT_BAD_INPUT) from None
    for note in report.notes:
        err.print(f"note: {escape(note)}")
    if report.failed:
        err.print("[bold red]the run's solve failed[/]: its last iterate is drawn and the report says so")
    for path in [*report.figures, report.markdown, report.html]:
        out.print(f"wrote {escape(str(path))}")


def draw_margin_figure(run_dir: Path) -> None:
    """compile-solve's margin figure (report-margins.png) in a run directory it just wrote; a plan
    that cannot be drawn (e.g. a failed solve's non-finite last iterate) is a note, not an error."""
    from pivotspec.report import ReportInputError, draw_margins  # matplotlib loads here

    try:
        out.print(f"margin figure: {escape(str(draw_margins(run_dir)))}")
    except ReportInputError as exc:
        err.print(f"note: no margin figure: {escape(exc.where)}: {escape('; '.join(exc.problems)[:300])}")
    except OSError as exc:
        err.print(
            f"note: no margin figure: cannot write into {escape(str(run_dir))}: {escape(exc.strerror or str(exc))}"
        )
