"""The `pivotspec` command line: thin Typer commands over the package's public API.

Exit codes: 0 success, 1 a failed solve or check, 2 bad input (spec errors, unreadable files).
"""

from __future__ import annotations

import typer

from .batch import batch_command
from .check import check_command
from .plan import compile_command, compile_solve_command
from .replay import FingerHelp, replay_command
from .report import report_command
from .specs import schema_command, show_command, validate_command
from .study import study_app

app = typer.Typer(
    name="pivotspec",
    help="Robust pivoting manipulation: plan frictional-stability-robust pivots and check them.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
app.command("validate")(validate_command)
app.command("show")(show_command)
app.command("schema")(schema_command)
app.command("compile-solve")(compile_solve_command)
app.command("compile")(compile_command)
app.command("check")(check_command)
app.command("report")(report_command)
app.command("replay", cls=FingerHelp)(replay_command)
app.add_typer(study_app, name="study")
app.command("batch")(batch_command)


def main() -> None:
    """Entry point of the `pivotspec` script and `python -m pivotspec`."""
    app()
