"""`write_report`: the figures, report.md and report.html of a run directory or a batch folder;
`draw_margins`: the margin figure alone (what compile-solve draws, and a batch may ask for)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import yaml

from pivotspec.model import PLAN_FILE, uncertainty_sets
from pivotspec.model.constraints import pairing
from pivotspec.outputfiles import write_bytes_atomic

from . import batchfigures, filmstrip, replayfigures, runfigures, trialfigures
from .document import Document, Drawn, markdown, to_html
from .source import (
    SUMMARY_FILE,
    TRIALS_FILE,
    BatchData,
    ReportInputError,
    RunData,
    is_batch_dir,
    is_run_dir,
    load_batch,
    load_run,
)
from .style import FORMATS, figure_bytes, paper_style, save

MD_FILE, HTML_FILE = "report.md", "report.html"
MARGINS = "report-margins"  # the margin figure's file name, without the extension


@dataclass(frozen=True)
class Report:
    """What `write_report` wrote: the folder, its kind ("run" or "batch"), the figure files, the
    two documents, and notes (what could not be drawn and why)."""

    folder: Path
    kind: str
    figures: list[Path]
    markdown: Path
    html: Path
    notes: list[str]
    failed: bool


def _draw(fig, folder: Path, name: str, fmt: str, caption: str) -> Drawn:
    """Save `fig` as `<folder>/<name>.<fmt>` and keep the image the HTML inlines."""
    inline_fmt = "png" if fmt == "pdf" else fmt
    inline = figure_bytes(fig, inline_fmt)
    file = f"{name}.{fmt}"
    save(fig, folder / file, fmt)
    return Drawn(file, caption, inline, inline_fmt)


def _write_drawn(folder: Path, file: str, data: bytes, caption: str, inline_fmt: str) -> Drawn:
    """An image made outside matplotlib's savefig (the GIF), written atomically and inlined as is."""
    write_bytes_atomic(folder / file, data)
    return Drawn(file, caption, data, inline_fmt)


def _trial_section(doc: Document, run: RunData, folder: Path, fmt: str, seed: int | None) -> list[str]:
    """The chosen trial of `run`'s replay: measured against planned, and its rendered frames as a
    filmstrip and a GIF, drawn into `folder`; returns the notes on what is missing."""
    data = trialfigures.load_trial(run, seed)
    doc.h(2, f"Trial seed {data.record.get('seed')}")
    doc.p(f"{run.name}: {data.label}. Choose another with `pivotspec report {folder.name} --trial SEED`.")
    doc.items(data.notes)
    if data.series is not None:
        doc.figure(
            _draw(
                trialfigures.tracking_figure(run, data),
                folder,
                "report-replay-trial",
                fmt,
                f"Replay {data.label}: theta, the finger force and the wall and floor normal forces, measured (solid) "
                "against planned (dashed: the plan at the measured angle; theta: the plan's own theta(t)).",
            )
        )
    if trialfigures.replans(data.record):
        doc.figure(
            _draw(
                trialfigures.mpc_figure(run, data),
                folder,
                "report-replay-mpc",
                fmt,
                f"Replay {data.label}: every MPC re-plan's worst margins and solve time (the whole call) against "
                "the control period; dotted: failed or overran, the previous plan kept.",
            )
        )
    if data.frames:
        caption = f"Replay {data.label}: the simulated scene (PyBullet tiny renderer) at {len(data.frames)} instants"
        doc.figure(
            _draw(trialfigures.filmstrip_figure(run, data), folder, "report-replay-filmstrip", fmt, caption + ".")
        )
        doc.figure(
            _write_drawn(folder, "report-replay.gif", trialfigures.gif_bytes(run, data), caption + ", animated.", "gif")
        )
    return data.notes


def _check_format(fmt: str) -> None:
    if fmt not in FORMATS:
        raise ReportInputError("--format", [f"expected one of {', '.join(FORMATS)}, got {fmt!r}"])


def draw_margins(run_dir: Path, fmt: str = "png") -> Path:
    """Draw the margin figure of a run directory into it (`report-margins.<fmt>`); returns its path."""
    _check_format(fmt)
    run = load_run(Path(run_dir))
    with paper_style():
        save(runfigures.margin_figure(run), run.path / f"{MARGINS}.{fmt}", fmt)
    return run.path / f"{MARGINS}.{fmt}"


def _margins_rows(run: RunData) -> list[list[str]]:
    """The worst case over K of every registered margin: label, value, unit, knot, note."""
    rows = []
    for u in uncertainty_sets():
        for m in u.margins:
            w = run.plan.margins.worst[m.field]
            value = "infeasible" if w.value is None else f"{w.value * m.factor:.6g}"
            note = f"capped ({u.cap_field or 'cap'}): a bound, not a measurement" if w.capped else ""
            rows.append([m.label, value, m.unit, "-" if w.knot is None else str(w.knot), note])
    finger = run.plan.margins.worst.get("finger_margin")  # docs/execution.md E6; absent in older plans
    if finger is not None:
        value = "undefined" if finger.value is None else f"{finger.value:.6g}"
        rows.append(
            ["finger margin*", value, "-", "-" if finger.knot is None else str(finger.knot), "1 - |f_tP|/(mu_P f_nP)"]
        )
    return rows


def _status_lines(run: RunData) -> tuple[str, list[str]]:
    """The verdict in one sentence, and the lines of failed checks and warnings."""
    cert = run.certificate
    if not run.solved:
        head = (
            f"SOLVE FAILED: status {run.plan.status}: {run.plan.message}. The figures show the solver's last "
            "iterate, which is not a plan."
        )
    else:
        head = f"Solved (status {run.plan.status})."
    if cert is None:
        return f"{head} Not checked: no certificate.json (`pivotspec check {run.path.name}` writes one).", []
    verdict = (
        f"{head} Certificate: {cert.verdict} ({len(cert.checks)} checks, {len(cert.lp)} LP re-solves, profile "
        f"{cert.profile})."
    )
    return verdict, [f"FAILED {line}" for line in cert.failures] + [f"warning: {line}" for line in cert.warnings]


def _run_document(run: RunData, fmt: str, seed: int | None = None) -> tuple[Document, list[str]]:
    doc = Document(f"pivotspec report: {run.name}")
    notes = []
    head, lines = _status_lines(run)
    doc.h(1, "Verdict")
    doc.p(head)
    doc.items(lines)
    doc.h(1, "Worst-case margins" + ("" if run.solved else " (of the last iterate, not a plan)"))
    doc.p(
        f"Over the margin knots K = {run.plan.margins.knots[0]}..{run.plan.margins.knots[-1]}, planned for uncertainty "
        f"{run.prob.uncertainty} ({run.formulation}), {pairing(run.prob)}."
    )
    doc.table(["margin", "value", "unit", "knot", "note"], _margins_rows(run))
    doc.h(1, "Figures")
    with paper_style():
        figures = (
            (
                runfigures.margin_figure,
                MARGINS,
                "Margins over time with the bounds of contacts A and B; worst case starred, capped knots in gray.",
            ),
            (
                runfigures.force_figure,
                "report-forces",
                "Finger force in its friction cone; normal forces at the wall (A) and the floor (B).",
            ),
            (
                runfigures.motion_figure,
                "report-motion",
                "The part's angle theta and the finger position p_y on the far face.",
            ),
            (
                filmstrip.filmstrip_figure,
                "report-filmstrip",
                "The pivot at evenly spread knots; forces on the part as arrows on one scale.",
            ),
        )
        for draw, name, caption in figures:
            doc.figure(_draw(draw(run), run.path, name, fmt, caption))
        doc.h(1, "Replay")
        if run.trials is None:
            if seed is not None:
                raise ReportInputError(
                    str(run.path), [f"--trial {seed}: no {TRIALS_FILE} (`pivotspec replay` writes it)"]
                )
            note = f"No replay: this run directory has no {TRIALS_FILE} (`pivotspec replay` writes it)."
            notes.append(note)
            doc.p(note)
        else:
            doc.p(f"{len(run.trials['trials'])} trials in {TRIALS_FILE}.")
            doc.figure(
                _draw(
                    replayfigures.replay_figure(run),
                    run.path,
                    "report-replay",
                    fmt,
                    "Replay trials: as planned, pivoted, and reasons of failure.",
                )
            )
            notes += _trial_section(doc, run, run.path, fmt, seed)
    doc.h(1, "Spec (resolved, SI units)")
    doc.code(yaml.safe_dump(run.plan.spec, sort_keys=False))
    return doc, notes


def _cell(value) -> str:
    if value is None:
        return "-"
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def _batch_document(batch: BatchData, fmt: str, seed: int | None = None) -> tuple[Document, list[str]]:
    doc = Document(f"pivotspec batch report: {batch.path.name}")
    notes = list(batch.notes)
    margins = [m for u in uncertainty_sets() for m in u.margins]
    doc.h(1, "Status")
    good = sum(r.status == "optimal" and r.verdict == "certified" for r in batch.rows)
    doc.p(f"{len(batch.rows)} variants: {good} solved and certified, {len(batch.rows) - good} not.")
    doc.items(notes)
    swept = [p for p in dict.fromkeys(k for r in batch.rows for k in r.swept)]
    headers = [
        "name",
        "formulation",
        *swept,
        "status",
        "verdict",
        *(f"{m.label} [{m.unit}]" for m in margins),
        "reason",
    ]
    rows = [
        [
            r.name,
            r.formulation,
            *(_cell(r.swept.get(p)) for p in swept),
            r.status,
            _cell(r.verdict),
            *(_cell(r.margins.get(m.field)) for m in margins),
            r.reason[:120],
        ]
        for r in batch.rows
    ]
    doc.table(headers, rows)
    doc.h(1, "Figures")
    with paper_style():
        if not batch.parameters:
            note = "No swept parameter besides the formulation: no margin-against-parameter figure."
            notes.append(note)
            doc.p(note)
        for p in batch.parameters:
            doc.figure(
                _draw(
                    batchfigures.sweep_figure(batch, p),
                    batch.path,
                    f"report-sweep-{p}",
                    fmt,
                    f"Worst-case margins against {p}, one line per formulation.",
                )
            )
        replay = replayfigures.batch_replay_figure(batch)
        if replay is None:
            note = f"No replay: no run directory of this batch holds {TRIALS_FILE}."
            notes.append(note)
            doc.p(note)
        else:
            doc.figure(
                _draw(
                    replay,
                    batch.path,
                    "report-replay",
                    fmt,
                    "Replay trials pivoted and as planned per planning mass and formulation.",
                )
            )
            first = next(load_run(r.run) for r in batch.rows if r.run is not None and (r.run / TRIALS_FILE).exists())
            doc.p(f"The trial drawn below is of the first replayed variant, {first.path.name}.")
            notes += _trial_section(doc, first, batch.path, fmt, seed)
        if replay is None and seed is not None:
            raise ReportInputError(
                str(batch.path), [f"--trial {seed}: no run directory of this batch holds {TRIALS_FILE}"]
            )
    return doc, notes


def write_report(folder: Path, fmt: str = "png", trial: int | None = None) -> Report:
    """Draw the report of a run directory (it holds plan.json) or a batch folder (summary.json or
    run directories inside) into that folder: the figures, report.md and report.html. `trial`: the
    seed of the replay trial to draw (default: the first as planned, else the first pivoted; of a
    batch, of its first replayed variant)."""
    _check_format(fmt)
    folder = Path(folder)
    if is_run_dir(folder):
        run = load_run(folder)
        (doc, notes), kind, failed = _run_document(run, fmt, trial), "run", not run.solved
    elif is_batch_dir(folder):
        batch = load_batch(folder)
        (doc, notes), kind, failed = _batch_document(batch, fmt, trial), "batch", False
    elif not folder.is_dir():
        raise ReportInputError(str(folder), ["no such directory (expected a run directory or a batch folder)"])
    else:
        raise ReportInputError(
            str(folder),
            [
                (
                    f"neither a run directory (no {PLAN_FILE}) nor a batch folder (no {SUMMARY_FILE}, no run "
                    "directory inside)"
                )
            ],
        )
    md = write_bytes_atomic(folder / MD_FILE, markdown(doc).encode())
    page = write_bytes_atomic(folder / HTML_FILE, to_html(doc).encode())
    return Report(folder, kind, [folder / d.file for d in doc.figures()], md, page, notes, failed)
