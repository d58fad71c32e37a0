"""`pivotspec study mass-mismatch`: plan with believed masses, replay on the true part, print the
tables, the verdicts and the replay speed (pivotspec.study)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape
from rich.table import Table

from .console import EXIT_BAD_INPUT, err, out, print_spec_error, writable_folder
from .replay import FingerHelp

study_app = typer.Typer(help="Studies that plan and replay several specs.", no_args_is_help=True)


def _split(text: str) -> tuple[str, ...]:
    return tuple(x.strip() for x in text.split(",") if x.strip())


def _levels(text: str) -> tuple[float, ...]:
    """Comma-separated friction errors (ValueError for one that is no number >= 0)."""
    try:
        levels = tuple(float(x) for x in _split(text))
    except ValueError:
        levels = (-1.0,)
    if not all(mu >= 0 for mu in levels):  # also NaN
        raise ValueError(f"--friction-levels: expected comma-separated numbers >= 0, got {text!r}")
    return levels


def _file_targets(paths: list[Path], true_mass: float, trials: int):
    """One target per given spec file, named by its stem (numbered when stems repeat)."""
    from pivotspec.spec import load_specs
    from pivotspec.study import Target

    stems = [p.stem for p in paths]
    names = [s if stems.count(s) == 1 else f"{s}#{i + 1}" for i, s in enumerate(stems)]
    return [Target(name, true_mass, tuple(load_specs(p)), trials) for name, p in zip(names, paths)]


def _print(record: dict, speed: dict | None) -> None:
    from pivotspec.study.report import NAME_COLUMNS, speed_line, tables, tests_line

    for text in tables(record):
        table = Table(title=text.title, title_justify="left")
        for col in text.header:
            table.add_column(col, no_wrap=col in NAME_COLUMNS)
        for row in text.rows:
            table.add_row(*(escape(c) for c in row))
        out.print(table)
    out.print(tests_line(record))
    for v in record["verdicts"]:
        out.print(escape(v["line"]))
    if line := speed_line(speed):
        out.print(line)


@study_app.command("mass-mismatch", cls=FingerHelp)
def mass_mismatch_command(
    specs: Annotated[
        list[Path] | None,
        typer.Argument(
            help=(
                "spec files (sweeps expanded), one target each; default: gear 1 and peg 1, paper and exec sweeps "
                "(package data)"
            ),
            show_default=False,
        ),
    ] = None,
    out_dir: Annotated[Path, typer.Option("--out", help="folder of the run directories and mass-mismatch.json")] = Path(
        "runs"
    ),
    true_mass: Annotated[
        str | None,
        typer.Option(
            "--true-mass", help="the simulated part's mass, for given spec files (default: 140g)", show_default=False
        ),
    ] = None,
    quick: Annotated[
        bool,
        typer.Option(
            "--quick", help="a smoke run: every plan, floating finger, default profile, 2 trials, no friction sweep"
        ),
    ] = False,
    trials: Annotated[
        int | None,
        typer.Option(
            "--trials",
            "-n",
            min=1,
            help="trials per mass cell: gear 1's (Table IV), or every given file's (default: 50)",
            show_default=False,
        ),
    ] = None,
    peg_trials: Annotated[
        int | None,
        typer.Option("--peg-trials", min=1, help="trials per mass cell of peg 1 (default: 20)", show_default=False),
    ] = None,
    friction_trials: Annotated[
        int | None,
        typer.Option(
            "--friction-trials", min=1, help="trials per friction-sweep cell (default: 20)", show_default=False
        ),
    ] = None,
    seed: Annotated[int, typer.Option("--seed", min=0, help="trial i uses seed S + i")] = 0,
    fingers: Annotated[
        str | None,
        typer.Option(
            "--fingers", help="comma-separated registered fingers: {fingers} (default: all)", show_default=False
        ),
    ] = None,
    profiles: Annotated[
        str | None,
        typer.Option(
            "--profiles",
            help="comma-separated replay profiles (stiffness levels) (default: default,stiff)",
            show_default=False,
        ),
    ] = None,
    mu_noise: Annotated[
        float, typer.Option("--mu-noise", min=0, help="relative friction error (std) of the mass cells")
    ] = 0.1,
    friction_levels: Annotated[
        str | None,
        typer.Option(
            "--friction-levels",
            help="friction errors of the sweep on the plans for the true mass ('' for none) (default: 0,0.1,0.2,0.3)",
            show_default=False,
        ),
    ] = None,
    force_noise: Annotated[str, typer.Option("--force-noise", help="finger-force noise per axis (std)")] = "0.05N",
    workers: Annotated[
        int | None, typer.Option("--workers", "-j", min=1, help="processes (default: CPU count)")
    ] = None,
    control: Annotated[
        str, typer.Option("--control", help="comma-separated controllers that replay the same trials: open, mpc")
    ] = "open",
    mpc_period: Annotated[
        float | None,
        typer.Option("--mpc-period", help="MPC control period [s] (default: each plan's dt)", show_default=False),
    ] = None,
    mpc_latency: Annotated[
        str,
        typer.Option(
            "--mpc-latency", help="0 (the simulation waits for each solve: a reproducible record) or measured"
        ),
    ] = "0",
) -> None:
    """Plan every spec, replay each certified plan on the true part, print the counts with their
    intervals, the tests of bilevel > benchmark and one verdict per configuration."""
    from pydantic import ValidationError

    from pivotspec.replay import CONTROLS, MpcSettings, load_replay_profile
    from pivotspec.replay.fingers import fingers as finger_names
    from pivotspec.spec import SpecError
    from pivotspec.study import FULL, QUICK, Scope, StudyConfig, default_targets, run_study

    from .replay import parse_quantity

    base = QUICK if quick else FULL
    try:
        scope = Scope(
            trials=trials or base.trials,
            peg_trials=peg_trials or base.peg_trials,
            friction_trials=friction_trials or base.friction_trials,
            fingers=base.fingers if fingers is None else _split(fingers),
            profiles=base.profiles if profiles is None else _split(profiles),
            friction_levels=base.friction_levels if friction_levels is None else _levels(friction_levels),
        )
        if specs:
            mass = parse_quantity(true_mass or "140g", "mass", "--true-mass")
            targets = _file_targets(specs, mass, scope.trials)
        elif true_mass is not None:
            raise ValueError(
                "--true-mass is for given spec files: the default study's parts have their own (140 g, 45 g)"
            )
        else:
            targets = default_targets(scope)
        controls = _split(control)
        if not controls or any(c not in CONTROLS for c in controls) or len(set(controls)) < len(controls):
            raise ValueError(f"--control: expected distinct ones of {', '.join(CONTROLS)}, got {control!r}")
        cfg = StudyConfig(
            seed=seed,
            fingers=scope.fingers,
            profiles=scope.profiles,
            mu_noise=mu_noise,
            friction_levels=scope.friction_levels,
            friction_trials=scope.friction_trials,
            force_noise=parse_quantity(force_noise, "force", "--force-noise"),
            controls=controls,
            mpc=MpcSettings(period=mpc_period, latency=mpc_latency),
        )
        for t in targets:  # built once here for its checks: a bad mass or noise is found before anything is planned
            for mu in (cfg.mu_noise, *cfg.friction_levels):
                cfg.perturbation(t.true_mass, mu)
        if not cfg.fingers or any(f not in finger_names() for f in cfg.fingers):
            raise ValueError(f"--fingers: expected some of {', '.join(finger_names())}, got {fingers!r}")
        if not cfg.profiles:
            raise ValueError(f"--profiles: expected some replay profiles, got {profiles!r}")
        for name in cfg.profiles:
            load_replay_profile(name)
    except SpecError as exc:  # a spec or replay profile file, with its lines
        print_spec_error(exc)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except OSError as exc:
        err.print(f"[bold red]error[/] {escape(str(exc))}")
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except (ValueError, ValidationError) as exc:
        err.print(f"[bold red]error[/] {escape(str(exc))}")
        raise typer.Exit(EXIT_BAD_INPUT) from None
    writable_folder(out_dir, "--out")  # before the plans: a study that cannot write is not found out at the end
    record, speed = run_study(targets, out_dir, cfg, workers or os.cpu_count() or 1)
    _print(record, speed)
    err.print(f"wrote {escape(str(out_dir / 'mass-mismatch.json'))}")
