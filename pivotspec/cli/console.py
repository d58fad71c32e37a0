"""Consoles, machine-readable output and the one way spec errors are printed.

On a terminal, tables are drawn by rich at the terminal's width. When stdout is not a terminal (a
pipe, a file, a log), nothing is wrapped at 80 columns and no styles are written: tables are
plain text as wide as their content (rows never split), and machine-readable output (`schema`, `show`) bypasses rich
altogether (`print_data`), so that it parses whatever the line length.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING

import typer
from rich.console import Console
from rich.markup import escape

if TYPE_CHECKING:  # the spec language loads pydantic and pint: not needed to print help
    from pivotspec.spec import SpecError

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2
#: the exit codes of a run stopped by SIGINT (Ctrl-C) and SIGTERM: 128 + signal number, as shells report
EXIT_SIGNAL = {2: 130, 15: 143}

#: a width no table reaches: off a terminal, rich must not wrap or fold anything
_UNWRAPPED = 1_000_000


def _stdout_console() -> Console:
    if sys.stdout.isatty():
        return Console(highlight=False)
    return Console(highlight=False, width=_UNWRAPPED, color_system=None, soft_wrap=True)


out = _stdout_console()
# soft wrap: an error line stays one line, whatever the terminal width, so editors and greps can parse it
err = Console(stderr=True, highlight=False, soft_wrap=True)


def print_data(text: str) -> None:
    """Machine-readable text (JSON, YAML) to stdout exactly as given: never wrapped, styled or highlighted."""
    sys.stdout.write(text)
    sys.stdout.flush()


def print_spec_error(exc: SpecError) -> None:
    """One line per issue: `file:line:col: field: message (got value)`, as compilers print them."""
    for issue in exc.issues:
        err.print(f"[bold red]error[/] {escape(str(issue))}")


def writable_folder(folder: Path, option: str) -> None:
    """Create `folder` (the output of `option`) or exit 2 saying why it cannot be, before any work."""
    from pivotspec.outputfiles import folder_problem

    if why := folder_problem(folder):  # says which part of the path is a file, or not writable
        err.print(f"[bold red]error[/] {option} {escape(str(folder))}: {escape(why)}")
        raise typer.Exit(EXIT_BAD_INPUT)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        err.print(
            f"[bold red]error[/] {option} {escape(str(folder))}: cannot create it ({escape(exc.strerror or str(exc))})"
        )
        raise typer.Exit(EXIT_BAD_INPUT) from None
