"""Planning commands: `compile-solve` (the main job) and `compile` (inspect the MPEC)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape
from rich.table import Table

from .console import EXIT_BAD_INPUT, EXIT_FAILED, err, out, print_spec_error, writable_folder
from .report import draw_margin_figure

SpecPath = Annotated[Path, typer.Argument(help="a spec file (YAML)", show_default=False)]
ProfileOption = Annotated[
    str | None, typer.Option("--profile", "-p", help="solver profile in solvers/ (default: the spec's)")
]


def _load(path: Path):
    """The spec at `path` (exit 2 on a spec error or a sweep)."""
    from pivotspec.spec import SpecError, load_spec

    try:
        spec = load_spec(path)
    except SpecError as exc:
        print_spec_error(exc)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    if spec.sweep:
        err.print(
            f"[red]error[/] {escape(str(path))}: has a sweep of several specs; run it with `pivotspec batch`, or "
            "pick one with `pivotspec show`"
        )
        raise typer.Exit(EXIT_BAD_INPUT)
    return spec


def _profile(name: str):
    """The solver profile, or exit 2 naming the known ones."""
    from pydantic import ValidationError

    from pivotspec.solve.profiles import load_profile, positioned

    try:
        prof = load_profile(name)
    except (FileNotFoundError, ValueError) as exc:
        err.print(
            "[red]error[/] solver profile: "
            f"{escape(str(positioned(name, exc) if isinstance(exc, ValidationError) else exc))}"
        )
        raise typer.Exit(EXIT_BAD_INPUT) from None
    if prof.backend == "ampl":  # found out before the model is built, not as the solve's traceback
        from pivotspec.solve.backends import find_ampl_ipopt

        if find_ampl_ipopt() is None:
            err.print(
                f"[red]error[/] solver profile {escape(name)}: backend: 'ampl' needs an AMPL ipopt executable "
                "(PIVOTSPEC_IPOPT, or an ASL-linked ipopt on PATH), and none was found; use backend 'nl' or 'auto'"
            )
            raise typer.Exit(EXIT_BAD_INPUT)
    return prof


def margins_table(plan) -> Table:
    """The worst-case margins over K of every registered kind, with the knot where each occurs; a
    margin that the LP's cap sets (not a contact) is marked "capped": it is a bound, not a measurement."""
    from pivotspec.model import margin_sets
    from pivotspec.model.constraints import plan_pairing

    K = plan.margins.knots
    table = Table(
        title=f"{plan.spec['name']}: worst cases over K = {K[0]}..{K[-1]}",
        title_justify="left",
        caption=plan_pairing(plan.spec),
        caption_justify="left",
    )
    for col in ("margin", "value", "unit", "knot", "note"):
        table.add_column(col, justify="right" if col in ("value", "knot") else "left")
    for u in margin_sets(plan.spec["robustness"]["uncertainty"]):  # and a joint box planned for
        for m in u.margins:
            worst = plan.margins.worst[m.field]
            value = "infeasible" if worst.value is None else f"{worst.value * m.factor:.6g}"
            note = f"capped ({u.cap_field or 'cap'})" if worst.capped else ""
            table.add_row(m.label, value, m.unit, "-" if worst.knot is None else str(worst.knot), note)
    finger = plan.margins.worst.get("finger_margin")  # docs/execution.md E6; absent in older plans
    if finger is not None:
        value = "undefined" if finger.value is None else f"{finger.value:.6g}"
        table.add_row(
            "finger margin*", value, "-", "-" if finger.knot is None else str(finger.knot), "1 - |f_tP|/(mu_P f_nP)"
        )
    return table


def solver_table(plan) -> Table:
    """Per solve stage: status, the relaxation eps of the point kept, backend, IPOPT iterations, compile and solve
    times."""
    table = Table(title="solver", title_justify="left")
    for col in ("stage", "status", "final eps", "backend", "profile", "iterations", "compile [s]", "solve [s]"):
        table.add_column(col)
    for st in plan.solver["stages"]:
        eps = "-" if st.get("final_relaxation") is None else f"{st['final_relaxation']:g}"
        table.add_row(
            st["stage"],
            st["status"],
            eps,
            st["backend"],
            st["profile"],
            str(st["iterations"]),
            f"{st['compile_time']:.2f}",
            f"{st['solve_time']:.2f}",
        )
    return table


def starts_table(plan) -> Table:
    """Per start of a multi-start solve: status, score, worst margins of the planned kind, effort; the kept one
    marked."""
    from pivotspec.model import uncertainty_set

    kind = plan.spec["robustness"]["uncertainty"]
    margins = [] if kind == "none" else uncertainty_set(kind).margins
    table = Table(
        title=f"starts ({sum(s.score is not None for s in plan.starts)} of {len(plan.starts)} certified)",
        title_justify="left",
    )
    for col in (
        "start",
        "status",
        "score",
        *(f"{m.label} [{m.unit}]" for m in margins),
        "iterations",
        "time [s]",
        "kept",
    ):
        table.add_column(escape(col))
    for st in plan.starts:
        values = ["-" if st.margins.get(m.field) is None else f"{st.margins[m.field] * m.factor:.6g}" for m in margins]
        table.add_row(
            escape(st.start),
            st.status,
            "-" if st.score is None else f"{st.score:.8g}",
            *values,
            str(st.iterations),
            f"{st.time:.1f}",
            "*" if st.kept else "",
        )
    return table


def compile_solve_command(
    spec: SpecPath,
    out_dir: Annotated[
        Path | None,
        typer.Option("--out", "-o", help="parent folder of the run directory (default: the spec's output.dir)"),
    ] = None,
    profile: ProfileOption = None,
    check: Annotated[bool, typer.Option(help="certify the plan independently (CVXPY LP re-solves, residuals)")] = True,
    figures: Annotated[
        bool, typer.Option(help="draw the margin figure into the run directory (report-margins.png)")
    ] = True,
) -> None:
    """Compile a spec to a Pyomo MPEC, solve it with IPOPT, check it, print the margins (exit 0 certified, 1 failed, 2 bad input)."""  # noqa: E501 (Typer help: a line break would show in the Commands panel of `pivotspec --help`)
    from pivotspec.api import run
    from pivotspec.rundir import UNCERTIFIED

    resolved = _load(spec)
    _profile(profile or resolved.solver)
    writable_folder(out_dir if out_dir is not None else Path(resolved.output.dir), "--out / output.dir")
    try:
        result = run(resolved, profile, out_dir, check=check)
    except OSError as exc:  # the disk filled up or the folder vanished while solving
        err.print(f"[bold red]error[/] cannot write the run directory: {escape(str(exc))}")
        raise typer.Exit(EXIT_BAD_INPUT) from None
    plan = result.solved.plan
    if plan.status == "optimal":  # a failed solve's last iterate is no plan: no margins shown
        out.print(margins_table(plan))
    out.print(solver_table(plan))
    if plan.starts:
        out.print(starts_table(plan))
    if plan.status != "optimal":  # before the check's verdict: the order things happened
        err.print(f"[bold red]solve failed[/]: status {plan.status}: {escape(plan.message)}")
    cert = result.certificate
    if cert is not None:
        style = "green" if cert.verdict == "certified" else "bold red"
        out.print(
            f"check: [{style}]{cert.verdict}[/] ({len(cert.checks)} checks, {len(cert.lp)} LP re-solves with "
            f"{', '.join(cert.solver_options)})"
        )
        for line in cert.failures:
            err.print(f"[bold red]FAILED[/] {escape(line)}")
        for line in cert.warnings:
            err.print(f"[yellow]warning[/] {escape(line)}")
    path = result.path
    assert path is not None  # run() writes the run directory unless told not to
    if figures:
        draw_margin_figure(path)
    out.print(f"run directory: {escape(str(path))}")
    if path.name.endswith(UNCERTIFIED):
        kept = path.with_name(path.name.removesuffix(UNCERTIFIED))
        err.print(
            f"[yellow]kept[/] the certified run {escape(str(kept))}: this run ({result.status}) is not certified and "
            "was written beside it"
        )
    if result.status != "optimal":
        raise typer.Exit(EXIT_FAILED)


def compile_command(
    spec: SpecPath,
    nl: Annotated[
        Path | None, typer.Option("--nl", help="also write the relaxed NLP (mpec.simple_nonlinear) as an AMPL NL file")
    ] = None,
) -> None:
    """Compile a spec and print the size of its MPEC: variables, constraints, complementarity pairs."""
    import pyomo.environ as pyo
    from pyomo.mpec import Complementarity

    from pivotspec.compile import compile_problem
    from pivotspec.model import problem_from_spec

    model = compile_problem(problem_from_spec(_load(spec))).model
    pairs = sum(len(c) for c in model.component_objects(Complementarity, active=True))
    n_vars = sum(1 for v in model.component_data_objects(pyo.Var, descend_into=True) if not v.fixed)
    n_cons = sum(1 for _ in model.component_data_objects(pyo.Constraint, active=True, descend_into=True))
    table = Table(title=f"{model.name}: compiled MPEC", title_justify="left")
    table.add_column("what")
    table.add_column("count", justify="right")
    for what, count in (
        ("free variables", n_vars),
        ("constraints (without pairs)", n_cons),
        ("complementarity pairs", pairs),
    ):
        table.add_row(what, str(count))
    out.print(table)
    if nl is not None:
        relaxed = model.clone()
        pyo.TransformationFactory("mpec.simple_nonlinear").apply_to(relaxed)
        try:
            relaxed.write(str(nl), format="nl")
        except OSError as exc:
            err.print(f"[bold red]error[/] --nl {escape(str(nl))}: {escape(exc.strerror or str(exc))}")
            raise typer.Exit(EXIT_BAD_INPUT) from None
        out.print(f"wrote {escape(str(nl))}")
