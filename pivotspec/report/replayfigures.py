"""Figures of replays (`trials.json` of `pivotspec replay`): success counts, read from the file only."""

from __future__ import annotations

from collections import Counter

import numpy as np

from .source import BatchData, RunData, load_run
from .style import DOUBLE, SINGLE, figure

HATCHES = ("", "////", "....", "xxxx", "\\\\\\\\", "++++")  # bars differ by hatch too (grayscale)


def outcome_counts(trials: dict) -> Counter:
    """"success" and each reason of failure -> number of trials."""
    return Counter("success" if t["success"] else str(t.get("reason") or "failed") for t in trials["trials"])


def replay_figure(run: RunData):
    """How many replay trials of this plan succeeded, and why the others failed."""
    counts = outcome_counts(run.trials)
    names = ["success", *sorted(n for n in counts if n != "success")]
    fig, ax = figure(SINGLE, 0.9 + 0.25 * len(names))
    bars = ax.barh(range(len(names)), [counts.get(n, 0) for n in names], color=["#009e73"] + ["#d55e00"] * (len(names) - 1), edgecolor="black")
    for bar, hatch in zip(bars, HATCHES * len(names)):
        bar.set_hatch(hatch)
    ax.set_yticks(range(len(names)), names)
    ax.invert_yaxis()
    ax.set_xlabel("trials [count]")
    ax.set_title(f"{run.name}: replay, {counts.get('success', 0)} of {sum(counts.values())} trials succeeded", loc="left")
    ax.legend([bars[0]], ["trial outcome"], loc="lower right")
    return fig


def batch_replay_figure(batch: BatchData):
    """Replay successes per planning mass (x) and formulation (bars) over the runs that were
    replayed; None when no run of the batch holds trials.json."""
    runs = [load_run(r.run) for r in batch.rows if r.run is not None and (r.run / "trials.json").exists()]
    if not runs:
        return None
    masses = sorted({run.plan.spec["object"]["mass"] for run in runs})
    forms = list(dict.fromkeys(run.formulation for run in runs))
    fig, ax = figure(DOUBLE, 2.4)
    width = 0.8 / len(forms)
    for j, form in enumerate(forms):
        ok = np.zeros(len(masses))
        total = np.zeros(len(masses))
        for run in (r for r in runs if r.formulation == form):
            i = masses.index(run.plan.spec["object"]["mass"])
            counts = outcome_counts(run.trials)
            ok[i] += counts.get("success", 0)
            total[i] += sum(counts.values())
        x = np.arange(len(masses)) + (j - (len(forms) - 1) / 2) * width
        ax.bar(x, total, width, color="white", edgecolor="black", linewidth=0.6, label="trials" if j == 0 else None)
        ax.bar(x, ok, width, color="#a0a0a0", hatch=HATCHES[j % len(HATCHES)], edgecolor="black", linewidth=0.6, label=f"successes, {form}")
    ax.set_xticks(range(len(masses)), [f"{1e3 * m:g}" for m in masses])
    ax.set_xlabel("planning mass [g]")
    ax.set_ylabel("replay trials [count]")
    ax.set_title(f"{batch.path.name}: replay successes per planning mass and formulation", loc="left")
    ax.legend(loc="best")
    return fig
