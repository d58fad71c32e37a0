"""Consoles and the one way spec errors are printed."""

from __future__ import annotations

from typing import TYPE_CHECKING

from rich.console import Console
from rich.markup import escape

if TYPE_CHECKING:  # the spec language loads pydantic and pint: not needed to print help
    from pivotspec.spec import SpecError

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2

out = Console(highlight=False)
# soft wrap: an error line stays one line, whatever the terminal width, so editors and greps can parse it
err = Console(stderr=True, highlight=False, soft_wrap=True)


def print_spec_error(exc: SpecError) -> None:
    """One line per issue: `file:line:col: field: message (got value)`, as compilers print them."""
    for issue in exc.issues:
        err.print(f"[bold red]error[/] {escape(str(issue))}")
