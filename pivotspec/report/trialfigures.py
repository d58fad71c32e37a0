"""Figures of one replay trial, read from the replay folder alone (docs/report.md):

- measured against planned: the angle theta over time (the trial's, and the plan's own theta(t)),
  the finger's normal and tangential force, the wall and floor normal forces, each against what
  the plan asks for at the measured angle (`replay/trial-<seed>.json`, pivotspec/replay/series.py);
- the rendered frames of the simulated scene (`replay/trial-<seed>-frame-<i>.png`) as a filmstrip
  and an animated GIF;
- under MPC, every re-plan of the trial (its `mpc` record in trials.json): the re-plan's worst
  margins and its solve time against the control period.

A trial without its series or frames is drawn as far as it goes; `notes` says what is missing.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass, field

import numpy as np
from PIL import Image

from pivotspec import mechanics
from pivotspec.inputfiles import read_json_bounded
from pivotspec.model import MAX_PLAN_BYTES, uncertainty_set

from .runfigures import CAP_STYLE, failed_note
from .source import TRIALS_FILE, ReportInputError, RunData
from .style import DOUBLE, SINGLE, figure, plt

GIF_FRAME_MS = 700  # every GIF frame is shown this long, the last one 3 x as long
GIF_SIZE = (3.2, 2.6)  # inches, at GIF_DPI
GIF_DPI = 100
FILMSTRIP_COLUMNS = 6
MEASURED = {"linestyle": "-", "linewidth": 1.1}
PLANNED = {"linestyle": "--", "linewidth": 0.9}
SERIES_COLUMNS = (
    "t",
    "theta",
    "planned_f_nP",
    "planned_f_tP",
    "planned_f_nA",
    "planned_f_nB",
    "measured_finger_x",
    "measured_finger_y",
    "measured_wall_x",
    "measured_floor_y",
)


@dataclass
class TrialData:
    """The chosen trial: its trials.json record, why it was chosen, its series (columns as arrays,
    None when missing), its frames (record, RGB image) and notes on what could not be read."""

    record: dict
    why: str
    series: dict[str, np.ndarray] | None = None
    frames: list[tuple[dict, np.ndarray]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def label(self) -> str:
        r = self.record
        if r["pivoted"]:
            verdict = (
                "as planned" if r["as_planned"] else f"pivoted, not as planned: {', '.join(r.get('misses') or [])}"
            )
        else:
            verdict = f"failed: {r.get('reason')} at t = {r.get('time_of_failure')} s"
        return f"trial seed {r.get('seed')} ({self.why}; {verdict})"


def choose_trial(trials: dict, seed: int | None, where: str) -> tuple[dict, str]:
    """The trial with `seed`, or by default the first one as planned, else the first pivoted one,
    else the first one."""
    records = trials["trials"]
    if not records:
        raise ReportInputError(where, ["holds no trials"])
    if seed is not None:
        chosen = next((r for r in records if r.get("seed") == seed), None)
        if chosen is None:
            raise ReportInputError(
                where,
                [f"--trial {seed}: no trial with that seed (seeds: {', '.join(str(r.get('seed')) for r in records)})"],
            )
        return chosen, f"--trial {seed}"
    for why, good in (
        ("the first trial as planned", lambda r: r["as_planned"]),
        ("the first pivoted trial", lambda r: r["pivoted"]),
    ):
        chosen = next((r for r in records if good(r)), None)
        if chosen is not None:
            return chosen, why
    return records[0], "the first trial; none pivoted"


def _series(run: RunData, record: dict, notes: list[str]) -> dict[str, np.ndarray] | None:
    name = record.get("series")
    if not name:
        notes.append(
            f"trial seed {record.get('seed')} has no time series in {TRIALS_FILE} (a replay before series were "
            "stored): "
            "no measured-against-planned figure"
        )
        return None
    path = run.path / str(name)
    try:
        columns = read_json_bounded(path, MAX_PLAN_BYTES, "trial series")["columns"]
        arrays = {c: np.asarray(columns[c], dtype=float) for c in SERIES_COLUMNS}
    except (ValueError, KeyError, TypeError) as exc:  # InputFileError is a ValueError
        notes.append(
            f"{path}: cannot read the trial's time series ({type(exc).__name__}: {exc}): no measured-against-planned "
            "figure"
        )
        return None
    if len({a.shape for a in arrays.values()}) != 1 or arrays["t"].ndim != 1 or not arrays["t"].size:
        notes.append(
            f"{path}: the series' columns are not one-dimensional lists of one length: no measured-against-planned "
            "figure"
        )
        return None
    return arrays


def _frames(run: RunData, record: dict, notes: list[str]) -> list[tuple[dict, np.ndarray]]:
    frames = record.get("frames") or []
    if not isinstance(frames, list) or not all(
        isinstance(f, dict) and {"file", "t", "theta_deg"} <= set(f) for f in frames
    ):
        notes.append(
            f'{run.path / TRIALS_FILE}: trial seed {record.get("seed")}: "frames" is not a list of '
            '{"file", "t", "theta_deg"}: no frame filmstrip or GIF'
        )
        return []
    if not frames:
        notes.append(
            f"trial seed {record.get('seed')} has no rendered frames (replayed with --frames 0, or before frames "
            "were stored): "
            "no frame filmstrip or GIF"
        )
    out, bad = [], []
    for frame in frames:
        path = run.path / str(frame.get("file"))
        try:
            with Image.open(path) as img:
                out.append((frame, np.asarray(img.convert("RGB"))))
        except (OSError, ValueError) as exc:
            bad.append(f"{frame.get('file')} ({type(exc).__name__})")
    if bad:
        notes.append(
            f"{run.path}: cannot read {len(bad)} of the {len(frames)} frames of trial seed {record.get('seed')}, "
            f"left out: {', '.join(bad)}"
        )
    return out


def load_trial(run: RunData, seed: int | None) -> TrialData:
    """The chosen trial of a run directory's trials.json, with what of its series and frames exists."""
    assert run.trials is not None  # chosen from a run with trials.json (report.build)
    record, why = choose_trial(run.trials, seed, str(run.path / TRIALS_FILE))
    data = TrialData(record, why)
    data.series = _series(run, record, data.notes)
    data.frames = _frames(run, record, data.notes)
    return data


def _finger_components(theta: np.ndarray, f_x: np.ndarray, f_y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World finger force on the part -> (normal f_nP, tangential f_tP) on the far face at angle theta
    (the inverse of `mechanics.finger_force`: [-f_nP, f_tP] = R(theta)^T [f_x, f_y])."""
    minus_n, t = mechanics.rotate(np.cos(theta), -np.sin(theta), f_x, f_y)
    return -minus_n, t


def _failure_line(ax, record: dict) -> None:
    if not record["pivoted"] and record.get("time_of_failure") is not None:
        ax.axvline(
            record["time_of_failure"],
            color="#d55e00",
            linestyle=(0, (1, 1)),
            linewidth=0.9,
            marker="none",
            label=f"failure: {record.get('reason')}",
        )


def tracking_figure(run: RunData, data: TrialData):
    """Theta, the finger force and the wall and floor normal forces of the trial, measured (solid)
    against planned (dashed: the plan at the measured angle; for theta, the plan's own theta(t))."""
    s = data.series
    assert s is not None  # drawn for a trial with its series (report.build)
    t = s["t"]
    every = max(1, len(t) // 12)
    fig, (ax_th, ax_f, ax_c) = figure(SINGLE, 4.9, nrows=3, sharex=True)
    kn = run.plan.knots
    ax_th.plot(t, np.degrees(s["theta"]), color="black", marker="none", label="theta measured", **MEASURED)
    ax_th.plot(
        kn.t,
        np.degrees(kn.theta),
        color="#0072b2",
        marker="o",
        markevery=max(1, len(kn.t) // 10),
        label="theta planned, plan's time",
        **PLANNED,
    )
    ax_th.axhline(math.degrees(run.prob.theta_goal), label="goal", **CAP_STYLE)
    if data.frames:
        times = [f["t"] for f, _ in data.frames]
        ax_th.plot(
            times,
            np.interp(times, t, np.degrees(s["theta"])),
            linestyle="none",
            marker="v",
            markersize=4,
            color="#009e73",
            label="rendered frames",
        )
    _failure_line(ax_th, data.record)
    ax_th.set_ylabel("angle theta [deg]")
    ax_th.set_title(f"{failed_note(run)}: replay\n{data.label}", loc="left", fontsize=6.5)
    ax_th.legend(loc="best", fontsize=5.5)
    f_n, f_t = _finger_components(s["theta"], s["measured_finger_x"], s["measured_finger_y"])
    for name, measured, planned, colour, marker in (
        ("normal f_nP", f_n, s["planned_f_nP"], "black", "o"),
        ("tangential f_tP", f_t, s["planned_f_tP"], "#d55e00", "s"),
    ):
        ax_f.plot(t, measured, color=colour, marker=marker, markevery=every, label=f"{name} measured", **MEASURED)
        ax_f.plot(
            t,
            planned,
            color=colour,
            marker=marker,
            markevery=(every // 2, every),
            markerfacecolor="white",
            label=f"{name} planned",
            **PLANNED,
        )
    _failure_line(ax_f, data.record)
    ax_f.set_ylabel("finger force [N]")
    ax_f.legend(loc="best", fontsize=5.5, ncol=2)
    for name, measured, planned, colour, marker in (
        ("wall f_nA", s["measured_wall_x"], s["planned_f_nA"], "#d55e00", "^"),
        ("floor f_nB", s["measured_floor_y"], s["planned_f_nB"], "#0072b2", "s"),
    ):
        ax_c.plot(t, measured, color=colour, marker=marker, markevery=every, label=f"{name} measured", **MEASURED)
        ax_c.plot(
            t,
            planned,
            color=colour,
            marker=marker,
            markevery=(every // 2, every),
            markerfacecolor="white",
            label=f"{name} planned",
            **PLANNED,
        )
    _failure_line(ax_c, data.record)
    ax_c.set_ylabel("contact normal force [N]")
    ax_c.set_xlabel("time t [s]")
    ax_c.legend(loc="best", fontsize=5.5, ncol=2)
    return fig


def replans(record: dict) -> list[dict]:
    """The MPC re-plans of a trial record ([] for an open-loop trial)."""
    return (record.get("mpc") or {}).get("replans") or []


def mpc_figure(run: RunData, data: TrialData):
    """Every MPC re-plan of the trial at its measurement time: the worst "+" and "-" margins it
    planned (over its remaining knots, in the plan's margin unit), and its solve time (the whole
    call) against the control period; re-plans that failed or overran (the previous plan kept)
    are dotted lines on both panels."""
    entries, settings = replans(data.record), data.record["mpc"]["settings"]
    t = np.array([e["t"] for e in entries])
    kept = np.array([e["outcome"] != "applied" for e in entries])
    fig, (ax_m, ax_s) = figure(SINGLE, 3.4, nrows=2, sharex=True)
    if run.prob.uncertainty != "none":
        info = uncertainty_set(run.prob.uncertainty).margins
        for m, key, colour, marker in zip(info, ("t_plus", "t_minus"), ("black", "#d55e00"), ("o", "s")):
            values = np.array([np.nan if e[key] is None else e[key] * m.factor for e in entries])
            ax_m.plot(t, values, color=colour, marker=marker, label=f"{m.label} of the re-plan", **MEASURED)
        ax_m.set_ylabel(f"worst margin [{info[0].unit}]")
    else:
        ax_m.text(0.5, 0.5, "benchmark plan: no margins", transform=ax_m.transAxes, ha="center", va="center")
    ax_s.plot(t, [e["solve_time"] for e in entries], color="#0072b2", marker="^", label="solve time", **MEASURED)
    ax_s.axhline(settings["period"], label=f"period {settings['period']:g} s", **CAP_STYLE)
    for ax in (ax_m, ax_s):
        for i, at in enumerate(t[kept]):
            ax.axvline(
                at,
                color="#d55e00",
                linestyle=(0, (1, 1)),
                linewidth=0.7,
                marker="none",
                label="failed or overran: plan kept" if i == 0 else None,
            )
        ax.legend(loc="best", fontsize=5.5)
    ax_s.set_ylabel("solve time [s]")
    ax_s.set_xlabel("measurement time t [s]")
    s = data.record["mpc"]["summary"]
    ax_m.set_title(
        f"{failed_note(run)}: MPC, latency {settings['latency']}\n{s['count']} re-plans, {s['failed']} failed, "
        f"{s['overrun']} overrun\n{data.label}",
        loc="left",
        fontsize=6.5,
    )
    return fig


def _frame_panel(ax, frame: dict, rgb: np.ndarray, xlabel: bool, ylabel: bool, fontsize: float = 6.5) -> None:
    """One rendered frame on the plan's world axes (mm), titled with its time and angle."""
    extent = frame.get("extent")
    unit = "mm" if extent else "px"  # a frame record without its window: pixels, said on the axes
    x0, x1, y0, y1 = (1e3 * v for v in extent) if extent else (0, rgb.shape[1], 0, rgb.shape[0])
    ax.imshow(rgb, extent=(x0, x1, y0, y1), interpolation="nearest")
    ax.grid(False)
    ax.set_title(f"t = {frame['t']:.2f} s\ntheta = {frame['theta_deg']:.0f} deg", fontsize=fontsize)
    if xlabel:
        ax.set_xlabel(f"x [{unit}]")
    if ylabel:
        ax.set_ylabel(f"y [{unit}]")


def filmstrip_figure(run: RunData, data: TrialData):
    """The rendered frames side by side (rows of FILMSTRIP_COLUMNS), on the plan's world axes."""
    n = len(data.frames)
    cols = min(n, FILMSTRIP_COLUMNS)
    rows = -(-n // cols)
    fig, axes = figure(DOUBLE, 0.35 + 1.45 * rows, nrows=rows, ncols=cols, squeeze=False, sharex=True, sharey=True)
    for i, (ax, (frame, rgb)) in enumerate(zip(axes.flat, data.frames)):
        _frame_panel(ax, frame, rgb, xlabel=i >= n - cols, ylabel=i % cols == 0)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    fig.suptitle(f"{failed_note(run)}: PyBullet replay, {data.label}", fontsize=7)  # one line: DOUBLE is wide
    return fig


def gif_bytes(run: RunData, data: TrialData) -> bytes:
    """The frames as an animated GIF (each frame drawn with its time and angle; fixed durations,
    no timestamp: the same frames give the same bytes)."""
    images = []
    for frame, rgb in data.frames:
        fig, ax = figure(*GIF_SIZE, dpi=GIF_DPI)
        _frame_panel(ax, frame, rgb, xlabel=True, ylabel=True, fontsize=7)
        fig.suptitle(f"{run.name}, trial seed {data.record.get('seed')}", fontsize=7)
        fig.canvas.draw()
        images.append(
            Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[:, :, :3]).quantize(
                colors=128, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE
            )
        )
        plt.close(fig)
    buf = io.BytesIO()
    durations = [GIF_FRAME_MS] * (len(images) - 1) + [3 * GIF_FRAME_MS]
    images[0].save(
        buf, format="GIF", save_all=True, append_images=images[1:], duration=durations, loop=0, optimize=False
    )
    return buf.getvalue()
