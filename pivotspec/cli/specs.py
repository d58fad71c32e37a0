"""Spec commands: `validate`, `show`, `schema`."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape
from rich.table import Table

from .console import EXIT_BAD_INPUT, err, out, print_data, print_spec_error

SpecPaths = Annotated[list[Path], typer.Argument(help="spec files (YAML)", show_default=False)]


def _summary(rows: list) -> Table:
    """(path, spec, number of runs) per valid file, as a table."""
    from pivotspec.spec import with_defaults

    table = Table(title="valid specs", title_justify="left")
    for col in ("name", "object", "mass", "N", "uncertainty", "K", "solver", "runs"):
        table.add_column(col, overflow="fold")
    for path, spec, runs in rows:
        k = with_defaults(spec).robustness.margin_knots
        table.add_row(
            spec.name if runs == 1 else str(path),
            f"{spec.object.shape} {spec.object.dimensions()}",
            f"{spec.object.mass * 1e3:g} g",
            str(spec.task.horizon),
            spec.robustness.uncertainty,
            f"{k.first}..{k.last}",
            spec.solver,
            str(runs) if runs == 1 else f"{runs} (sweep)",
        )
    return table


def validate_command(specs: SpecPaths) -> None:
    """Check spec files; print every error of every file (file:line:col), or a summary of the valid ones."""
    from pivotspec.spec import SpecError, load_specs

    rows, failed = [], 0
    for path in specs:
        try:
            variants = load_specs(path)
        except SpecError as exc:
            print_spec_error(exc)
            failed += 1
            continue
        rows.append((path, variants[0], len(variants)))
    if rows:
        out.print(_summary(rows))
    if failed:
        err.print(f"[red]{failed} of {len(specs)} spec file(s) invalid[/]")
        raise typer.Exit(EXIT_BAD_INPUT)


def show_command(spec: Annotated[Path, typer.Argument(help="a spec file")]) -> None:
    """Print the fully resolved spec in SI units (after extends and defaults); sweeps: every variant."""
    from pivotspec.rundir import spec_yaml
    from pivotspec.spec import SpecError, load_specs

    try:
        variants = load_specs(spec)
    except SpecError as exc:
        print_spec_error(exc)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    print_data("---\n".join(spec_yaml(v) for v in variants))


def schema_command(
    output: Annotated[Path | None, typer.Option("-o", "--output", help="write the schema to this file")] = None,
) -> None:
    """Print (or write) the JSON Schema of the spec language."""
    from pivotspec.spec.schema import json_schema_text

    text = json_schema_text()
    if output is None:
        print_data(text)
        return
    try:
        output.write_text(text)
    except OSError as exc:
        err.print(f"[red]error[/] cannot write {escape(str(output))}: {escape(exc.strerror or str(exc))}")
        raise typer.Exit(EXIT_BAD_INPUT) from None
    err.print(f"wrote {escape(str(output))}")
