"""Figures of replays (`trials.json` of `pivotspec replay`): pivoted and as-planned counts, read from the file only."""

from __future__ import annotations

from collections import Counter

import numpy as np

from .source import BatchData, RunData, load_run
from .style import DOUBLE, SINGLE, figure

HATCHES = ("", "////", "....", "xxxx", "\\\\\\\\", "++++")  # bars differ by hatch too (grayscale)


AS_PLANNED, PIVOTED = "as planned", "pivoted, misses"  # pivoted, not as planned


def outcome(trial: dict) -> str:
    """One trial's outcome: AS_PLANNED, PIVOTED or its reason of failure."""
    if trial["pivoted"]:
        return AS_PLANNED if trial["as_planned"] else PIVOTED
    return str(trial.get("reason") or "failed")


def outcome_counts(trials: dict) -> Counter:
    """AS_PLANNED, PIVOTED and each reason of failure -> number of trials."""
    return Counter(outcome(t) for t in trials["trials"])


def replay_figure(run: RunData):
    """How many replay trials of this plan pivoted, how many as planned, and why the others failed."""
    assert run.trials is not None  # drawn for a run with trials.json (report.build)
    counts = outcome_counts(run.trials)
    names = [AS_PLANNED, PIVOTED, *sorted(n for n in counts if n not in (AS_PLANNED, PIVOTED))]
    fig, ax = figure(SINGLE, 0.9 + 0.25 * len(names))
    colours = ["#009e73", "#56b4e9"] + ["#d55e00"] * (len(names) - 2)
    bars = ax.barh(range(len(names)), [counts.get(n, 0) for n in names], color=colours, edgecolor="black")
    for bar, hatch in zip(bars, HATCHES * len(names)):
        bar.set_hatch(hatch)
    ax.set_yticks(range(len(names)), names)
    ax.invert_yaxis()
    ax.set_xlabel("trials [count]")
    pivoted = counts.get(AS_PLANNED, 0) + counts.get(PIVOTED, 0)
    ax.set_title(
        f"{run.name}: {pivoted}/{sum(counts.values())} pivoted, {counts.get(AS_PLANNED, 0)} as planned", loc="left"
    )
    ax.legend([bars[0]], ["trial outcome"], loc="lower right")
    return fig


def batch_replay_figure(batch: BatchData):
    """Replay trials pivoted and as planned per planning mass (x) and formulation (bars) over the
    runs that were replayed; None when no run of the batch holds trials.json."""
    runs = [load_run(r.run) for r in batch.rows if r.run is not None and (r.run / "trials.json").exists()]
    if not runs:
        return None
    masses = sorted({run.plan.spec["object"]["mass"] for run in runs})
    forms = list(dict.fromkeys(run.formulation for run in runs))
    fig, ax = figure(DOUBLE, 2.4)
    width = 0.8 / len(forms)
    for j, form in enumerate(forms):
        pivoted, planned, total = np.zeros(len(masses)), np.zeros(len(masses)), np.zeros(len(masses))
        for run in (r for r in runs if r.formulation == form):
            i = masses.index(run.plan.spec["object"]["mass"])
            assert run.trials is not None  # runs with trials.json only
            counts = outcome_counts(run.trials)
            planned[i] += counts.get(AS_PLANNED, 0)
            pivoted[i] += counts.get(AS_PLANNED, 0) + counts.get(PIVOTED, 0)
            total[i] += sum(counts.values())
        x = np.arange(len(masses)) + (j - (len(forms) - 1) / 2) * width
        hatch = HATCHES[j % len(HATCHES)]
        ax.bar(x, total, width, color="white", edgecolor="black", linewidth=0.6, label="trials" if j == 0 else None)
        ax.bar(
            x, pivoted, width, color="#c8c8c8", hatch=hatch, edgecolor="black", linewidth=0.6, label=f"pivoted, {form}"
        )
        ax.bar(
            x,
            planned,
            width,
            color="#707070",
            hatch=hatch,
            edgecolor="black",
            linewidth=0.6,
            label=f"as planned, {form}",
        )
    ax.set_xticks(range(len(masses)), [f"{1e3 * m:g}" for m in masses])
    ax.set_xlabel("planning mass [g]")
    ax.set_ylabel("replay trials [count]")
    ax.set_title(
        f"{batch.path.name}: replay trials pivoted and as planned per planning mass and formulation", loc="left"
    )
    ax.legend(loc="best")
    return fig
