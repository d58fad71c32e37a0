"""Figures of a batch: every worst-case margin against each swept parameter, one line per formulation."""

from __future__ import annotations

import re
from functools import cache

import numpy as np

from pivotspec.model import uncertainty_sets
from pivotspec.spec import Spec

from .source import BatchData
from .style import DOUBLE, figure


@cache
def _schema() -> dict:
    return Spec.model_json_schema()


def field_unit(path: str) -> str:
    """The SI unit of a spec field (dotted path) as its schema describes it ("kg" for object.mass),
    "-" for a number without one."""
    schema = _schema()
    defs = schema.get("$defs", {})
    nodes = [schema]
    for part in path.split("."):
        found = []
        for node in nodes:
            for option in [node, *node.get("anyOf", []), *node.get("oneOf", [])]:
                option = defs.get(option.get("$ref", "").rsplit("/", 1)[-1], option)
                if part in option.get("properties", {}):
                    found.append(option["properties"][part])
        nodes = found
    for node in nodes:
        match = re.search(r"\[([^;\]]+)", node.get("description", ""))
        if match:
            return match.group(1).strip()
    return "-"


def _axis(values: list) -> tuple[np.ndarray, list[str] | None]:
    """x positions of swept values: the numbers themselves, or category indices with tick labels."""
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return np.asarray(values, dtype=float), None
    labels = sorted({str(v) for v in values})
    return np.asarray([labels.index(str(v)) for v in values], dtype=float), labels


def sweep_figure(batch: BatchData, parameter: str):
    """Every worst-case margin (panels, display units of the registry) against `parameter`, one
    line per formulation; a variant that did not solve leaves a gap and an x on the axis."""
    margins = [m for u in uncertainty_sets() for m in u.margins]
    ncols = 2
    nrows = -(-len(margins) // ncols)
    fig, axes = figure(DOUBLE, 1.7 * nrows + 0.5, nrows=nrows, ncols=ncols, sharex=True, squeeze=False)
    x_all, labels = _axis([r.swept.get(parameter) for r in batch.rows])
    formulations = list(dict.fromkeys(r.formulation for r in batch.rows))
    for ax, m in zip(axes.flat, margins):
        ax.set_prop_cycle(None)
        for form in formulations:
            idx = [i for i, r in enumerate(batch.rows) if r.formulation == form]
            order = sorted(idx, key=lambda i: x_all[i])
            y = np.array(
                [
                    np.nan if batch.rows[i].margins.get(m.field) is None else batch.rows[i].margins[m.field]
                    for i in order
                ]
            )
            line = ax.plot(x_all[order], y, label=form)[0]
            failed = [i for i in order if batch.rows[i].status != "optimal"]
            if failed:
                ax.plot(
                    x_all[failed],
                    np.zeros(len(failed)),
                    linestyle="none",
                    marker="x",
                    markersize=5,
                    color=line.get_color(),
                )
        ax.set_ylabel(f"worst {m.label} [{m.unit}]")
        if labels is not None:
            ax.set_xticks(range(len(labels)), labels)
    for ax in axes[-1]:
        ax.set_xlabel(f"{parameter} [{field_unit(parameter)}]")
    for ax in axes.flat[len(margins) :]:
        ax.set_visible(False)
    handles, names = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, [f"formulation {n}" for n in names], loc="outside lower center", ncol=len(names))
    fig.suptitle(
        f"{batch.path.name}: worst-case margins against {parameter} (x on the axis: variant not solved)", fontsize=8
    )
    return fig
