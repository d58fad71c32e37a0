"""`pivotspec check RUN_DIR_OR_PLAN_JSON`: certify a plan, write certificate.json, exit 0/1/2."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape
from rich.table import Table

from .console import EXIT_BAD_INPUT, EXIT_FAILED, err, out

VERDICT_STYLE = {"pass": "green", "warn": "yellow", "fail": "bold red"}


def certificate_path(plan_file: Path) -> Path:
    """certificate.json next to a run directory's plan.json; <stem>.certificate.json next to any other file."""
    from pivotspec.check import CERTIFICATE_FILE, PLAN_FILE

    name = CERTIFICATE_FILE if plan_file.name == PLAN_FILE else f"{plan_file.stem}.{CERTIFICATE_FILE}"
    return plan_file.parent / name


def _table(cert) -> Table:
    """Every check of a `Certificate`: worst value, tolerance, where, verdict."""
    table = Table(title=f"checks of {cert.plan} ({cert.uncertainty}, profile {cert.profile})", title_justify="left")
    table.add_column("check", no_wrap=True)
    for col in ("worst", "tolerance", "where", "verdict"):
        table.add_column(col, overflow="fold")
    for c in cert.checks:
        worst = "not comparable" if c.value is None else f"{c.value:.3g} {c.unit}"
        where = "" if c.knot is None else f"{c.at} {c.knot}"
        verdict = f"[{VERDICT_STYLE[c.verdict]}]{c.verdict}[/]"
        table.add_row(c.name, worst, f"{c.tolerance:g} {c.unit}", where, verdict)
    return table


def check_command(
    target: Annotated[Path, typer.Argument(help="a run directory holding plan.json, or a plan JSON file", show_default=False)],
    profile: Annotated[str | None, typer.Option("--profile", help="solver profile whose tolerances apply (default: the plan's)")] = None,
    output: Annotated[Path | None, typer.Option("-o", "--output", help="certificate file (default: next to the plan)")] = None,
    write: Annotated[bool, typer.Option("--write/--no-write", help="write the certificate file")] = True,
) -> None:
    """Independently certify a plan: LP re-solves of every margin and residuals of every constraint."""
    from pivotspec.check import PlanInputError, certify_plan, load_plan, write_certificate

    try:
        plan, plan_file = load_plan(target)
        cert = certify_plan(plan, profile=profile)
    except PlanInputError as exc:
        for problem in exc.problems:
            err.print(f"[bold red]error[/] {escape(exc.where)}: {escape(problem)}")
        raise typer.Exit(EXIT_BAD_INPUT) from None
    out.print(_table(cert))
    if write:
        path = output or certificate_path(plan_file)
        try:
            write_certificate(cert, path)
        except OSError as exc:
            err.print(f"[bold red]error[/] cannot write {escape(str(path))}: {escape(exc.strerror or str(exc))}")
            raise typer.Exit(EXIT_BAD_INPUT) from None
        err.print(f"wrote {escape(str(path))}")
    for line in cert.warnings:
        err.print(f"[yellow]warning[/] {escape(line)}")
    if cert.verdict != "certified":
        for line in cert.failures:
            err.print(f"[bold red]FAILED[/] {escape(line)}")
        err.print(f"[bold red]{escape(cert.plan)}: not certified ({len(cert.failures)} failed check(s))[/]")
        raise typer.Exit(EXIT_FAILED)
    out.print(f"[green]{escape(cert.plan)}: certified[/] ({len(cert.checks)} checks, {len(cert.lp)} LPs)")
