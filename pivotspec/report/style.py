"""The one figure style of pivotspec's reports, and saving figures deterministically.

Figures are sized for a two-column paper (3.5 in single column, 7.16 in double), use one fixed
font (DejaVu Sans, bundled with matplotlib, drawn as paths in SVG) and tell their lines apart by
line style and marker as well as colour, so they read in grayscale. Saved files carry no date:
the same run drawn twice gives byte-identical SVGs.
"""

from __future__ import annotations

import io
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

import matplotlib

matplotlib.use("Agg")  # headless: the report never opens a window

import matplotlib.pyplot as plt
from cycler import cycler

from pivotspec.outputfiles import write_bytes_atomic

if TYPE_CHECKING:  # matplotlib's names of its rcParams (3.10 on; annotations only)
    from matplotlib.typing import RcKeyType

FORMATS = ("png", "svg", "pdf")
SINGLE, DOUBLE = 3.5, 7.16  # column widths of a two-column paper [in]
DPI = 200  # PNG resolution [dots per inch]

# colour, line style and marker change together: each line differs from the next in all three
_CYCLE = (
    cycler(color=["#000000", "#d55e00", "#0072b2", "#009e73", "#cc79a7", "#e69f00"])
    + cycler(linestyle=["-", "--", ":", "-.", (0, (5, 1, 1, 1)), (0, (1, 1))])
    + cycler(marker=["o", "s", "^", "v", "D", "x"])
)

STYLE: dict[RcKeyType, Any] = {
    "font.family": "DejaVu Sans",
    "font.size": 7.5,
    "axes.titlesize": 7.5,
    "axes.labelsize": 7.5,
    "legend.fontsize": 6.5,
    "xtick.labelsize": 6.5,
    "ytick.labelsize": 6.5,
    "axes.prop_cycle": _CYCLE,
    "axes.grid": True,
    "grid.color": "#d0d0d0",
    "grid.linewidth": 0.4,
    "lines.linewidth": 1.0,
    "lines.markersize": 3.0,
    "legend.frameon": False,
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "figure.constrained_layout.use": True,
    "svg.fonttype": "path",  # glyphs as paths: the same drawing whatever fonts a viewer has
    "svg.hashsalt": "pivotspec",  # fixed ids inside the SVG
    "pdf.fonttype": 42,
    "path.simplify": False,
}

# no date, no software version: the bytes depend on the data only
METADATA = {
    "png": {"Software": None},
    "svg": {"Date": None, "Creator": None},
    "pdf": {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None},
}


@contextmanager
def paper_style():
    """Draw inside this block: the report's rcParams, restored afterwards."""
    with matplotlib.rc_context(STYLE):
        yield


def figure(width: float, height: float, **kwargs):
    """A new figure and its axes (`plt.subplots` arguments), `width` x `height` in inches."""
    return plt.subplots(figsize=(width, height), **kwargs)


def figure_bytes(fig, fmt: str) -> bytes:
    """The figure as a file of format `fmt` (png, svg, pdf), without timestamps."""
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, metadata=METADATA[fmt])
    return buf.getvalue()


def save(fig, path: Path, fmt: str) -> Path:
    """Write the figure to `path` atomically (a temporary file, then a rename) and close it."""
    data = figure_bytes(fig, fmt)
    plt.close(fig)
    return write_bytes_atomic(path, data)
