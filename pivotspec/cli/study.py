"""`pivotspec study mass-mismatch`: plan with believed masses, replay on the true part, print the table."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape
from rich.table import Table

from .console import EXIT_BAD_INPUT, err, out, print_spec_error, writable_folder

study_app = typer.Typer(help="Studies that plan and replay several specs.", no_args_is_help=True)
SWEEP = Path(__file__).resolve().parents[2] / "specs" / "sweeps" / "gear1-mass-mismatch.yaml"


def _split(text: str) -> tuple[str, ...]:
    return tuple(x.strip() for x in text.split(",") if x.strip())


@study_app.command("mass-mismatch")
def mass_mismatch_command(
    specs: Annotated[list[Path] | None, typer.Argument(help="spec files (sweeps expanded); default: specs/sweeps/gear1-mass-mismatch.yaml", show_default=False)] = None,
    out_dir: Annotated[Path, typer.Option("--out", help="folder of the run directories and mass-mismatch.json")] = Path("runs"),
    true_mass: Annotated[str, typer.Option("--true-mass", help="the simulated part's mass")] = "140g",
    trials: Annotated[int, typer.Option("--trials", "-n", min=1)] = 10,
    seed: Annotated[int, typer.Option("--seed", min=0, help="trial i uses seed S + i")] = 0,
    fingers: Annotated[str, typer.Option("--fingers", help="comma-separated: floating, iiwa")] = "floating,iiwa",
    profiles: Annotated[str, typer.Option("--profiles", help="comma-separated replay profiles (stiffness levels)")] = "soft,default,stiff",
    mu_noise: Annotated[float, typer.Option("--mu-noise", min=0, help="relative friction error (std)")] = 0.1,
    force_noise: Annotated[str, typer.Option("--force-noise", help="finger-force noise per axis (std)")] = "0.05N",
    workers: Annotated[int | None, typer.Option("--workers", "-j", min=1, help="processes (default: CPU count)")] = None,
) -> None:
    """Plan every spec, replay each certified plan on the true part, print successes per finger and stiffness."""
    from pydantic import ValidationError

    from pivotspec.replay import FINGERS, load_replay_profile
    from pivotspec.spec import SpecError, load_specs
    from pivotspec.study import StudyConfig, fmt, main_reasons, run_study, success_cells

    from .replay import parse_quantity

    try:
        loaded = [s for path in (specs or [SWEEP]) for s in load_specs(path)]
    except SpecError as exc:
        print_spec_error(exc)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except OSError as exc:
        err.print(f"[bold red]error[/] {escape(str(exc))}")
        raise typer.Exit(EXIT_BAD_INPUT) from None
    try:
        cfg = StudyConfig(true_mass=parse_quantity(true_mass, "mass", "--true-mass"), trials=trials, seed=seed,
                          fingers=_split(fingers), profiles=_split(profiles), mu_noise=mu_noise,
                          force_noise=parse_quantity(force_noise, "force", "--force-noise"))
        cfg.perturbation  # built once here for its checks: a bad mass or noise is found before anything is planned
        bad = [f for f in cfg.fingers if f not in FINGERS]
        if bad or not cfg.fingers:
            raise ValueError(f"--fingers: expected some of {', '.join(FINGERS)}, got {fingers!r}")
        for name in cfg.profiles:
            load_replay_profile(name)
    except SpecError as exc:  # a replay profile file, with its lines
        print_spec_error(exc)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except (ValueError, ValidationError) as exc:
        err.print(f"[bold red]error[/] {escape(str(exc))}")
        raise typer.Exit(EXIT_BAD_INPUT) from None
    writable_folder(out_dir, "--out")  # before the plans: a study that cannot write is not found out at the end
    record = run_study(loaded, out_dir, cfg, workers or os.cpu_count() or 1)
    table = Table(title=f"mass mismatch: plans replayed on a {1e3 * cfg.true_mass:g} g part, {cfg.trials} trials each, "
                        f"friction error {cfg.mu_noise:g}, force noise {cfg.force_noise:g} N", title_justify="left")
    for col in ("planned g", "formulation", "cone use", "eps+* N", "eps-* N", "needs eps N"):
        table.add_column(col)
    for finger in cfg.fingers:
        for name in cfg.profiles:
            table.add_column(f"{finger} {name}")
    table.add_column("failures", overflow="fold")
    for row in record["rows"]:
        table.add_row(f"{1e3 * row['planned_mass']:g}", row["formulation"], fmt(row["cone_usage"]), fmt(row["eps_plus"]),
                      fmt(row["eps_minus"]), fmt(row["eps_needed"]), *success_cells(row, cfg), main_reasons(row))
    out.print(table)
    sp = record["speed"]
    if sp:
        out.print(f"replay speed: {sp['sim_seconds_per_wall_second_per_core']:.2f} simulated s per wall s per core "
                  f"({sp['trials']} trials, {sp['wall_time']:.0f} s wall on {sp['workers']} processes)")
    err.print(f"wrote {escape(str(out_dir / 'mass-mismatch.json'))}")
