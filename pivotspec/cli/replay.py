"""`pivotspec replay RUN_DIR`: seeded PyBullet trials of a certified plan, judged; trials.json."""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.markup import escape
from rich.table import Table
from typer.core import TyperCommand, TyperOption

from .console import EXIT_BAD_INPUT, err, out, print_spec_error, writable_folder

if TYPE_CHECKING:
    from typer import _click  # Typer's own copy of click, whose objects its commands get

MU_PAIRS = ("wall", "floor", "finger")


class FingerHelp(TyperCommand):
    """A command whose `--finger` / `--fingers` help names the registered fingers, read from the
    registry only when the help is shown (it imports PyBullet: every command would start slower)."""

    def format_help(self, ctx: _click.Context, formatter: _click.HelpFormatter) -> None:
        from pivotspec.replay.fingers import finger, fingers

        names = ", ".join(f"{name} ({finger(name).summary})" for name in fingers())
        for param in self.params:
            if isinstance(param, TyperOption) and param.help and "{fingers}" in param.help:
                param.help = param.help.format(fingers=names)
        super().format_help(ctx, formatter)


def _fail(message: str) -> None:
    err.print(f"[bold red]error[/] {escape(message)}")
    raise typer.Exit(EXIT_BAD_INPUT)


def parse_mu(text: str | None) -> dict[str, float]:
    """`wall=0.3,floor=0.3,finger=0.8` (any subset) -> {pair: mu}; ValueError saying what is expected."""
    if not text:
        return {}
    out: dict[str, float] = {}
    for item in text.split(","):
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or name not in MU_PAIRS:
            raise ValueError(f"--true-mu: expected pair=value with pair one of {', '.join(MU_PAIRS)}, got {item!r}")
        try:
            mu = float(value)
        except ValueError:
            raise ValueError(f"--true-mu: {name}: expected a number, got {value!r}") from None
        if not mu >= 0:
            raise ValueError(f"--true-mu: {name}: a friction coefficient must be >= 0, got {mu}")
        out[name] = mu
    return out


def parse_quantity(text: str, dimension: str, option: str) -> float:
    """A number (SI) or a quantity with units (`140g`, `0.05 N`) -> SI float; ValueError naming the option."""
    from pivotspec.spec.units import to_si

    try:
        return float(text)
    except ValueError:
        pass
    try:
        return to_si(text, dimension)
    except ValueError as exc:
        raise ValueError(f"{option}: {exc}") from None


def parse_com(text: str | None) -> tuple[float, float]:
    """`dx,dy` CoM shift in the body frame, lengths with units (`2mm,0`) or metres -> (m, m)."""
    if not text:
        return (0.0, 0.0)
    parts = text.split(",")
    if len(parts) != 2:
        raise ValueError(f"--true-com: expected dx,dy (e.g. '2mm,-1mm'), got {text!r}")
    dx, dy = (parse_quantity(p.strip(), "length", "--true-com") for p in parts)
    return dx, dy


def _table(payload: dict) -> Table:
    s = payload["summary"]
    table = Table(
        title=f"replay of {payload['plan']} ({payload['config']['finger']} finger, profile "
        f"{payload['config']['profile']['name']}): {s['pivoted']}/{s['trials']} pivoted, {s['as_planned']} as planned",
        title_justify="left",
    )
    for col in (
        "seed",
        "pivoted",
        "as planned",
        "reason / misses",
        "at [s]",
        "theta max [deg]",
        "finger force rms / peak err",
        "mu wall/floor/finger",
    ):
        table.add_column(col, overflow="fold")
    for r in payload["trials"]:
        tp, ff = r["true_params"], r["finger_force"]
        pivoted = "[green]yes[/]" if r["pivoted"] else "[bold red]no[/]"
        planned = "[green]yes[/]" if r["as_planned"] else "no"
        at = "" if r["time_of_failure"] is None else f"{r['time_of_failure']:.2f}"
        table.add_row(
            str(r["seed"]),
            pivoted,
            planned,
            r["reason"] or ", ".join(r["misses"]),
            at,
            f"{r['theta_max_deg']:.1f}",
            f"{100 * ff['rms_relative']:.1f} % / {ff['peak_error']:.2f} N",
            f"{tp['mu_wall']:.3f}/{tp['mu_floor']:.3f}/{tp['mu_finger']:.3f}",
        )
    return table


def _mpc_line(summary: dict, settings: dict) -> str:
    """The re-solve times of an MPC replay (`settings`: a trial's, with its period [s]), for after the trials table."""
    m = summary["mpc"]
    times = (
        "no re-plan ran"
        if not m["count"]
        else (
            f"solve time median {m['solve_time_median']:.3f} s, p95 {m['solve_time_p95']:.3f} s, max "
            f"{m['solve_time_max']:.3f} s"
        )
    )
    return (
        f"MPC: {m['count']} re-plans ({m['applied']} applied; {m['failed']} failed and {m['overrun']} overrun kept the "
        f"previous plan); {times} (period {settings['period']:g} s, latency {settings['latency']})"
    )


def _control(control: str, period: float | None, latency: str | None):
    """The MPC settings of `--control mpc` (None for open loop); ValueError naming the option."""
    from pivotspec.replay import CONTROLS, MpcSettings

    if control not in CONTROLS:
        raise ValueError(f"--control: expected one of {', '.join(CONTROLS)}, got {control!r}")
    if control == "open":
        given = [name for name, value in (("--mpc-period", period), ("--mpc-latency", latency)) if value is not None]
        if given:
            raise ValueError(f"{given[0]}: only with --control mpc")
        return None
    return MpcSettings(period=period, latency=latency or "measured")


def replay_command(
    run_dir: Annotated[
        Path, typer.Argument(help="a run directory holding plan.json and certificate.json", show_default=False)
    ],
    trials: Annotated[int, typer.Option("--trials", "-n", min=1, help="number of seeded trials")] = 1,
    seed: Annotated[int, typer.Option("--seed", min=0, help="trial i uses seed S + i")] = 0,
    true_mass: Annotated[
        str | None, typer.Option("--true-mass", help="simulated mass, e.g. 140g (default: the plan's)")
    ] = None,
    true_com: Annotated[
        str | None, typer.Option("--true-com", help="CoM shift dx,dy in the body frame, e.g. 2mm,0")
    ] = None,
    true_mu: Annotated[
        str | None, typer.Option("--true-mu", help="simulated frictions, e.g. wall=0.3,floor=0.3,finger=0.8")
    ] = None,
    mu_noise: Annotated[
        float, typer.Option("--mu-noise", min=0, help="relative friction error (std) per pair and trial")
    ] = 0.0,
    force_noise: Annotated[
        str, typer.Option("--force-noise", help="finger-force noise per axis (std), e.g. 0.05N")
    ] = "0",
    record: Annotated[
        Path | None, typer.Option("--record", help="MCAP recording (FILE-<seed>.mcap for several trials)")
    ] = None,
    workers: Annotated[
        int | None, typer.Option("--workers", "-j", min=1, help="parallel processes (default: CPU count)")
    ] = None,
    finger: Annotated[str, typer.Option("--finger", help="a registered finger: {fingers}")] = "floating",
    profile: Annotated[
        str, typer.Option("--profile", help="replay profile (pivotspec/replay/profiles) or a YAML file")
    ] = "default",
    force: Annotated[bool, typer.Option("--force", help="replay a plan that is not certified")] = False,
    frames: Annotated[
        int, typer.Option("--frames", min=0, max=60, help="rendered frames per trial, in RUN_DIR/replay/ (0: none)")
    ] = 6,  # = replay.trials.FRAMES, MAX_FRAMES (not imported for --help)
    control: Annotated[
        str,
        typer.Option("--control", help="open (follow the plan) or mpc (re-plan from the measured state every period)"),
    ] = "open",
    mpc_period: Annotated[
        float | None,
        typer.Option("--mpc-period", help="MPC control period [s] (default: the plan's dt)", show_default=False),
    ] = None,
    mpc_latency: Annotated[
        str | None,
        typer.Option(
            "--mpc-latency",
            help=(
                "measured (a re-plan takes effect after its solve time) or 0 (the simulation waits) (default: measured)"
            ),
            show_default=False,
        ),
    ] = None,
) -> None:
    """Replay a plan in PyBullet on a part whose true parameters may differ from the planned ones."""
    from pivotspec.api import replay
    from pivotspec.outputfiles import not_replaceable
    from pivotspec.replay import ReplayInputError
    from pivotspec.replay.fingers import fingers
    from pivotspec.replay.trials import record_path
    from pivotspec.spec import SpecError

    if finger not in fingers():
        _fail(f"--finger: expected one of {', '.join(fingers())}, got {finger!r}")
    try:
        mass = None if true_mass is None else parse_quantity(true_mass, "mass", "--true-mass")
        com, mu, noise = parse_com(true_com), parse_mu(true_mu), parse_quantity(force_noise, "force", "--force-noise")
        mpc = _control(control, mpc_period, mpc_latency)
    except ValueError as exc:
        _fail(str(exc))
    if record is not None:  # before any trial: a recording that cannot be written is not found out at the end
        for seed_i in range(seed, seed + trials):
            path = Path(record_path(record, seed_i, trials))
            if why := not_replaceable(path):
                _fail(f"--record {path}: {why} (an MCAP file path, FILE.mcap)")
        writable_folder(record.parent, "--record's folder")
    try:
        result = replay(
            run_dir,
            trials,
            seed=seed,
            finger=finger,
            true_mass=mass,
            true_com=com,
            true_mu=mu,
            mu_noise=mu_noise,
            force_noise=noise,
            profile=profile,
            mpc=mpc,
            frames=frames,
            workers=workers or os.cpu_count() or 1,
            record=record,
            force=force,
        )
    except SpecError as exc:  # the replay profile, with the line and field of each problem
        print_spec_error(exc)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except (ValueError, ReplayInputError) as exc:
        _fail(str(exc))
    payload = result.data
    out.print(_table(payload))
    s = payload["summary"]
    reasons = ", ".join(f"{k} {v}" for k, v in s["reasons"].items()) or "none"
    misses = ", ".join(f"{k} {v}" for k, v in s["misses"].items()) or "none"
    out.print(
        f"{s['pivoted']}/{s['trials']} pivoted, {s['as_planned']}/{s['trials']} as planned; failures: {reasons}; "
        f"misses: {misses}; "
        f"{s['sim_seconds_per_wall_second_per_core']:.2f} simulated s per wall s per core"
    )
    if "mpc" in s:
        out.print(_mpc_line(s, payload["trials"][0]["mpc"]["settings"]))
    err.print(f"wrote {escape(str(run_dir / 'trials.json'))}")
