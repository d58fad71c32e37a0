"""The pivot as a filmstrip (the paper's Fig. 4): the part, the wall and the floor at a few knots,
with the contact points and the forces on the part drawn as arrows on one scale for every panel."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import FancyArrowPatch, Polygon

from pivotspec import mechanics

from .runfigures import failed_note
from .source import RunData
from .style import DOUBLE, figure

PANELS = 5  # knots shown: evenly spread over 0..N
ARROW_SHARE = 0.3  # a typical force is drawn this share of the part's length long
ARROW_PERCENTILE = 75  # "typical": this percentile of every force at every knot (a few large ones leave the panel)
FORCE_STYLE = {  # colour and width per force; they also differ by where they act
    "finger": ("#000000", "finger force at P"),
    "wall": ("#d55e00", "wall force at A (f_nA, f_tA)"),
    "floor": ("#0072b2", "floor force at B (f_tB, f_nB)"),
    "weight": ("#808080", "weight m g at C"),
}


def filmstrip_knots(N: int, panels: int = PANELS) -> list[int]:
    """`panels` knots evenly spread over 0..N, first and last included."""
    return sorted({round(float(x)) for x in np.linspace(0, N, min(panels, N + 1))})


def _forces(run: RunData, k: int) -> dict[str, tuple[tuple[float, float], tuple[float, float]]]:
    """Force name -> (point of application [m], world force vector [N]) at knot k."""
    kn = run.plan.knots
    f_x, f_y = mechanics.finger_force(kn.theta[k], kn.f_nP[k], kn.f_tP[k])
    return {
        "finger": (kn.P[k], (float(f_x), float(f_y))),
        "wall": (kn.A[k], (kn.f_nA[k], kn.f_tA[k])),  # wall normal along +x, friction along +y
        "floor": (kn.B[k], (kn.f_tB[k], kn.f_nB[k])),  # floor friction along +x, normal along +y
        "weight": (kn.C[k], (0.0, run.prob.mg)),
    }


def _outline(run: RunData, theta: float) -> list[np.ndarray]:
    """The part's rectangles in world coordinates [mm] at angle theta."""
    geom = run.prob.geom
    polys = []
    for rect in geom.rects:
        xb, yb = rect.corners()
        wx, wy = mechanics.body_to_world(geom, theta, np.array(xb), np.array(yb))
        polys.append(1e3 * np.column_stack([wx, wy]))
    return polys


def _scene(ax, extent: float) -> None:
    """Wall (x < 0) and floor (y < 0), hatched, in mm."""
    pad = 0.12 * extent
    ax.fill_between(
        [-pad, 0.0], [-pad, -pad], [1.15 * extent] * 2, color="#f0f0f0", hatch="////", edgecolor="#a0a0a0", linewidth=0
    )
    ax.fill_between(
        [-pad, 1.15 * extent], [-pad, -pad], [0.0, 0.0], color="#f0f0f0", hatch="////", edgecolor="#a0a0a0", linewidth=0
    )
    ax.plot([0, 0, 1.15 * extent], [1.15 * extent, 0, 0], color="black", linewidth=0.8, linestyle="-", marker="none")
    ax.set_xlim(-pad, 1.15 * extent)
    ax.set_ylim(-pad, 1.15 * extent)
    ax.set_aspect("equal")


def filmstrip_figure(run: RunData, panels: int = PANELS):
    """The part at `panels` knots, forces as arrows: one scale (mm per N) for every arrow and panel."""
    knots = filmstrip_knots(run.prob.N, panels)
    extent = 1e3 * run.prob.geom.L
    sizes = [math.hypot(*f) for k in range(run.prob.N + 1) for _, f in _forces(run, k).values()]
    typical = float(np.percentile(sizes, ARROW_PERCENTILE))
    scale = ARROW_SHARE * extent / typical if typical > 0 else 1.0  # mm per N
    fig, axes = figure(DOUBLE, 2.3, ncols=len(knots), sharey=True, squeeze=False)
    kn = run.plan.knots
    for ax, k in zip(axes[0], knots):
        _scene(ax, extent)
        for poly in _outline(run, kn.theta[k]):
            ax.add_patch(Polygon(poly, closed=True, facecolor="#c8c8c8", edgecolor="black", linewidth=0.8))
        for name, (point, force) in _forces(run, k).items():
            x, y = 1e3 * np.asarray(point)
            color, _ = FORCE_STYLE[name]
            # a patch, not an annotation: an arrow longer than the panel is cut at its edge, not dropped
            ax.add_patch(
                FancyArrowPatch(
                    (x, y),
                    (x + scale * force[0], y + scale * force[1]),
                    arrowstyle="-|>",
                    color=color,
                    linewidth=1.0,
                    shrinkA=0,
                    shrinkB=0,
                    mutation_scale=6,
                )
            )
        for label in ("A", "B", "P", "C"):
            x, y = 1e3 * np.asarray(getattr(kn, label)[k])
            ax.plot([x], [y], marker="+" if label == "C" else "o", color="black", markersize=3.5, linestyle="none")
            ax.annotate(label, (x, y), xytext=(2, 2), textcoords="offset points", fontsize=6)
        ax.set_title(f"k = {k}, t = {kn.t[k]:.1f} s\ntheta = {math.degrees(kn.theta[k]):.0f} deg", fontsize=6.5)
        ax.set_xlabel("x [mm]")
    axes[0][0].set_ylabel("y [mm]")
    ref = _round_force(typical)
    handles = [Line2D([], [], color=c, linewidth=1.0, label=text) for c, text in FORCE_STYLE.values()]
    handles.append(Line2D([], [], color="none", label=f"arrows: {ref:g} N = {ref * scale:.0f} mm in every panel"))
    fig.legend(handles=handles, loc="outside lower center", ncol=5, fontsize=6)
    fig.suptitle(f"{failed_note(run)}: the pivot at {len(knots)} knots", fontsize=8)
    return fig


def _round_force(x: float) -> float:
    """A round reference force near x [N] (1, 2 or 5 times a power of ten) for the arrow scale."""
    if x <= 0:
        return 1.0
    p = 10 ** math.floor(math.log10(x))
    return min((1, 2, 5, 10), key=lambda m: abs(m * p - x)) * p
