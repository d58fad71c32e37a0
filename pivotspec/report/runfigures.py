"""Figures of one run: margin trajectories with their contact bounds, contact forces, the motion.

Every number comes from the run directory: the plan's arrays, the registry's `MarginInfo` (label,
unit, SI -> display factor) and each kind's LP rows evaluated on the plan's own positions and
finger forces (the bounds a contact puts on a margin). Nothing is re-solved.
"""

from __future__ import annotations

import math

import numpy as np

from pivotspec.model import MarginInfo, Problem, UncertaintySet, uncertainty_sets

from .source import RunData
from .style import DOUBLE, SINGLE, figure

CONTACTS = ("A", "B")  # the rows that keep a contact: wall at A, floor at B
CONTACT_STYLE = {
    "A": {"linestyle": "--", "marker": "^", "color": "#d55e00"},
    "B": {"linestyle": ":", "marker": "s", "color": "#0072b2"},
}
CAP_STYLE = {"linestyle": "-.", "color": "#808080", "linewidth": 0.8, "marker": "none"}
CAPPED_LABEL = "capped knots (a bound, not a measurement)"
MARGIN_STYLE = {"linestyle": "-", "marker": "o", "color": "black"}


def _nan(values) -> np.ndarray:
    """A margin list (None = infeasible LP) as floats with nan."""
    return np.array([np.nan if v is None else v for v in values], dtype=float)


def contact_bounds(prob: Problem, run: RunData, u: UncertaintySet) -> dict[str, dict[str, np.ndarray]]:
    """Per margin field of kind `u`: the upper bound b/a (si_unit) that each row with a > 0 puts on
    y at each knot of K ("A", "B" and "cap" rows), nan where the row bounds nothing (a <= 0) or the
    kind is undefined for the task. The margin is the least of them (where the LP is feasible)."""
    fields = [m.field for m in u.margins]
    if u.undefined(prob):
        return {f: {} for f in fields}
    state = run.plan.knots.margin_state(prob)
    n = len(state.K)
    lp = u.rows(prob, state.pos, state.f_x, state.f_y)
    out = {}
    for f, rows in zip(fields, (lp.plus, lp.minus)):
        bounds = {}
        for row in rows:
            if row.name in (*CONTACTS, "cap"):
                a, b = (np.broadcast_to(np.asarray(v, dtype=float), (n,)) for v in (row.a, row.b))
                with np.errstate(divide="ignore", invalid="ignore"):
                    bounds[row.name] = np.where(a > 0, b / np.where(a > 0, a, 1.0), np.nan)
        out[f] = bounds
    return out


def _worst_text(run: RunData, m: MarginInfo) -> str:
    worst = run.plan.margins.worst[m.field]
    if worst.value is None:
        return "infeasible" if worst.knot is None else f"LP infeasible at k = {worst.knot}"
    capped = " (capped)" if worst.capped else ""
    return f"worst {worst.value * m.factor:.3g} {m.unit} at k = {worst.knot}{capped}"


def _ylim(ax, values: np.ndarray, cap: np.ndarray | None) -> None:
    """Zoom on the margin (and its cap): contact bounds far above it would flatten the curve."""
    finite = np.concatenate([values[np.isfinite(values)], cap[np.isfinite(cap)] if cap is not None else []])
    top = float(finite.max()) if finite.size else 1.0
    top = top if top > 0 else 1.0
    low = min(0.0, float(finite.min()) if finite.size else 0.0)
    ax.set_ylim(low - 0.08 * top, 1.25 * top)


def _margin_panel(ax, run: RunData, m: MarginInfo, bounds: dict[str, np.ndarray], t: np.ndarray, every: int) -> None:
    """One margin over time: y* (solid), the bounds of contacts A and B and the cap drawn over it,
    capped knots underlaid in gray, the worst case starred and written in the title."""
    y = _nan(run.plan.margins.of(m.field)) * m.factor
    capped = np.array(run.plan.margins.capped.get(m.field, [False] * len(y)), dtype=bool)
    if capped.any():
        ax.plot(
            t,
            np.where(capped, y, np.nan),
            color="#b0b0b0",
            linewidth=5,
            solid_capstyle="butt",
            marker="none",
            label=CAPPED_LABEL,
        )
    ax.plot(t, y, markevery=every, label="margin y*", linewidth=1.4, **MARGIN_STYLE)
    for name in CONTACTS:
        if name in bounds and np.isfinite(bounds[name]).any():
            ax.plot(
                t,
                bounds[name] * m.factor,
                markevery=(every // 2, every),
                label=f"bound of contact {name}",
                **CONTACT_STYLE[name],
                linewidth=0.8,
            )
    cap = bounds.get("cap")
    if cap is not None:
        ax.plot(t, cap * m.factor, label="cap", **CAP_STYLE)
    worst = run.plan.margins.worst[m.field]
    if worst.value is not None and worst.knot is not None:  # a worst case has its knot
        k = run.plan.margins.knots.index(worst.knot)
        ax.plot(
            [t[k]],
            [y[k]],
            linestyle="none",
            marker="*",
            markersize=9,
            color="white",
            markeredgecolor="black",
            label="worst case",
        )
    _ylim(ax, y, None if cap is None else cap * m.factor)
    ax.set_title(f"{m.label}: {_worst_text(run, m)}", loc="left")
    ax.set_ylabel(f"{m.label} [{m.unit}]")


def shared_legend(fig, axes, ncol: int = 6) -> None:
    """One legend under the figure for every line label used in `axes` (each label once)."""
    entries: dict = {}  # label -> its first handle
    for ax in np.ravel(axes):
        for handle, label in zip(*ax.get_legend_handles_labels()):
            entries.setdefault(label, handle)
    fig.legend(entries.values(), entries.keys(), loc="outside lower center", ncol=min(ncol, len(entries)))


def failed_note(run: RunData) -> str:
    """A figure's heading: the run's name, and FAILED with the solver's status when it did not solve."""
    if run.solved:
        return run.name
    return f"{run.name}: SOLVE FAILED (status {run.plan.status}); last iterate shown"


def margin_figure(run: RunData):
    """The margin trajectories of every registered kind (rows) and direction (columns) over the
    margin knots, with the per-knot bounds that contacts A and B and the cap put on them."""
    kinds = uncertainty_sets()
    fig, axes = figure(DOUBLE, 1.9 * len(kinds) + 0.3, nrows=len(kinds), ncols=2, sharex=True, squeeze=False)
    K = run.plan.margins.knots
    t = np.asarray(run.plan.knots.t)[K]
    every = max(1, len(K) // 10)
    for row, u in zip(axes, kinds):
        bounds = contact_bounds(run.prob, run, u)
        for ax, m in zip(row, u.margins):
            if u.undefined(run.prob):
                ax.text(
                    0.5, 0.5, f"{u.name}: undefined for this task", ha="center", va="center", transform=ax.transAxes
                )
                ax.set_ylabel(f"{m.label} [{m.unit}]")
                continue
            _margin_panel(ax, run, m, bounds[m.field], t, every)
    for ax in axes[-1]:
        ax.set_xlabel("time t [s]")
    shared_legend(fig, axes)
    fig.suptitle(f"{failed_note(run)}: margins over K = {K[0]}..{K[-1]}", fontsize=8)
    return fig


def force_figure(run: RunData):
    """Contact forces over time: the finger's normal and tangential force inside its friction cone
    |f_tP| <= mu_P f_nP, and the normal forces at A (wall) and B (floor) with their bound f_u."""
    k = run.plan.knots
    t = np.asarray(k.t)
    cone = run.prob.mu_P * np.asarray(k.f_nP)
    fig, (top, bottom) = figure(SINGLE, 3.6, nrows=2, sharex=True)
    top.fill_between(t, -cone, cone, color="#e8e8e8", label=f"friction cone ±mu_P f_nP (mu_P = {run.prob.mu_P:g})")
    top.plot(t, cone, color="#808080", linestyle="-.", linewidth=0.7, marker="none")
    top.plot(t, -cone, color="#808080", linestyle="-.", linewidth=0.7, marker="none")
    every = max(1, len(t) // 12)
    top.plot(t, k.f_nP, color="black", linestyle="-", marker="o", markevery=every, label="normal f_nP")
    top.plot(t, k.f_tP, color="#d55e00", linestyle="--", marker="s", markevery=every, label="tangential f_tP")
    top.set_ylabel("finger force [N]")
    top.set_title(failed_note(run), loc="left")
    top.legend(loc="best")
    bottom.plot(
        t, k.f_nA, color="#d55e00", linestyle="--", marker="^", markevery=every, label="wall normal f_nA (at A)"
    )
    bottom.plot(
        t, k.f_nB, color="#0072b2", linestyle=":", marker="s", markevery=every, label="floor normal f_nB (at B)"
    )
    if math.isfinite(run.prob.f_u):
        bottom.axhline(run.prob.f_u, label=f"bound f_u = {run.prob.f_u:.3g} N", **CAP_STYLE)
    bottom.set_ylabel("contact normal force [N]")
    bottom.set_xlabel("time t [s]")
    bottom.legend(loc="best")
    return fig


def motion_figure(run: RunData):
    """The part's angle theta and the finger position p_y on the far face (0..w_F) over time."""
    k = run.plan.knots
    t = np.asarray(k.t)
    every = max(1, len(t) // 12)
    fig, (top, bottom) = figure(SINGLE, 3.0, nrows=2, sharex=True)
    top.plot(t, np.degrees(k.theta), color="black", marker="o", markevery=every, label="theta (planned)")
    top.axhline(math.degrees(run.prob.theta_goal), label="goal", **CAP_STYLE)
    top.set_ylabel("angle theta [deg]")
    top.set_title(failed_note(run), loc="left")
    top.legend(loc="best")
    bottom.plot(
        t, 1e3 * np.asarray(k.p_y), color="black", marker="o", markevery=every, label="p_y (finger on the far face)"
    )
    bottom.axhline(0.0, linestyle="--", color="#808080", linewidth=0.8, marker="none", label="face edges 0 and w_F")
    bottom.axhline(1e3 * run.prob.geom.w_F, linestyle="--", color="#808080", linewidth=0.8, marker="none")
    bottom.set_ylabel("finger position p_y [mm]")
    bottom.set_xlabel("time t [s]")
    bottom.legend(loc="best")
    return fig
