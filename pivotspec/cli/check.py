"""`pivotspec check RUN_DIR_OR_PLAN_JSON`: certify a plan, write certificate.json, exit 0/1/2."""

from __future__ import annotations

import os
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
    for c in cert.checks + cert.executability:
        worst = "not comparable" if c.value is None else f"{c.value:.3g} {c.unit}"
        where = "" if c.knot is None else f"{c.at} {c.knot}"
        verdict = f"[{VERDICT_STYLE[c.verdict]}]{c.verdict}[/]"
        table.add_row(c.name, worst, f"{c.tolerance:g} {c.unit}", where, verdict)
    return table


def _unwritable(path: Path, plan_file: Path | None) -> str | None:
    """Why the certificate may not be written at `path` (None: it may): not a file's place, or it
    would replace the plan being checked or another file of a run directory."""
    from pivotspec.model import PLAN_FILE
    from pivotspec.outputfiles import not_replaceable
    from pivotspec.rundir import RUN_FILE, SPEC_FILE

    folder = path.parent
    if why := not_replaceable(path):
        return why
    if plan_file is not None and path.exists() and os.path.samefile(path, plan_file):
        return "is the plan being checked"
    if path.name in (RUN_FILE, SPEC_FILE, PLAN_FILE) and (folder / RUN_FILE).exists():
        return f"would replace the run directory's own {path.name}"
    if not folder.is_dir():
        return f"folder {folder} does not exist"
    if not os.access(folder, os.W_OK | os.X_OK):
        return f"folder {folder} is not writable"
    return None


def _refuse_unwritable(path: Path, plan_file: Path | None = None) -> None:
    """Exit 2 before any check runs if the certificate file cannot be written at `path`."""
    if why := _unwritable(path, plan_file):
        err.print(f"[bold red]error[/] cannot write the certificate {escape(str(path))}: {escape(why)}")
        raise typer.Exit(EXIT_BAD_INPUT)


def check_command(
    target: Annotated[
        Path, typer.Argument(help="a run directory holding plan.json, or a plan JSON file", show_default=False)
    ],
    profile: Annotated[
        str | None, typer.Option("--profile", help="solver profile whose tolerances apply (default: the plan's)")
    ] = None,
    output: Annotated[
        Path | None, typer.Option("-o", "--output", help="certificate file (default: next to the plan)")
    ] = None,
    write: Annotated[bool, typer.Option("--write/--no-write", help="write the certificate file")] = True,
) -> None:
    """Independently certify a plan: LP re-solves of every margin and residuals of every constraint."""
    from pivotspec.check import PlanInputError, certify_plan, load_plan

    if write and output is not None:
        _refuse_unwritable(output)
    try:
        plan, plan_file = load_plan(target)
        path = output or certificate_path(plan_file)
        if write:
            _refuse_unwritable(path, plan_file)
        cert = certify_plan(plan, profile=profile)
    except PlanInputError as exc:
        for problem in exc.problems:
            err.print(f"[bold red]error[/] {escape(exc.where)}: {escape(problem)}")
        raise typer.Exit(EXIT_BAD_INPUT) from None
    out.print(_table(cert))
    for line in cert.warnings:
        err.print(f"[yellow]warning[/] {escape(line)}")
    if cert.verdict != "certified":
        for line in cert.failures:
            err.print(f"[bold red]FAILED[/] {escape(line)}")
        err.print(f"[bold red]{escape(cert.plan)}: not certified ({len(cert.failures)} failed check(s))[/]")
    else:
        out.print(f"[green]{escape(cert.plan)}: certified[/] ({len(cert.checks)} checks, {len(cert.lp)} LPs)")
    if write:
        _write(cert, path, plan_file)
    if cert.verdict != "certified":
        raise typer.Exit(EXIT_FAILED)


def _write(cert, path: Path, plan_file: Path) -> None:
    """Write the `Certificate`; when it is a run directory's own, run.json's verdict follows it."""
    from pivotspec.check import PLAN_FILE, write_certificate
    from pivotspec.rundir import RUN_FILE, record_verdict

    try:
        write_certificate(cert, path)
        run_file = plan_file.parent / RUN_FILE
        if path == certificate_path(plan_file) and plan_file.name == PLAN_FILE:
            if record_verdict(plan_file.parent, cert.verdict):
                err.print(f"updated {escape(str(run_file))}: verdict {cert.verdict}")
            elif run_file.exists():  # unreadable: it keeps its old verdict, and the user should know
                err.print(
                    f"[yellow]warning[/] {escape(str(run_file))} is not a readable run record: its verdict was not "
                    "updated"
                )
    except OSError as exc:
        err.print(f"[bold red]error[/] cannot write {escape(str(path))}: {escape(exc.strerror or str(exc))}")
        raise typer.Exit(EXIT_BAD_INPUT) from None
    err.print(f"wrote {escape(str(path))}")
