"""pivotspec.report: the figures of a paper and a shareable report, from run directories alone.

`write_report(folder, fmt)` draws a run directory (margins with their contact bounds, contact
forces, the motion, a filmstrip of the pivot; when `trials.json` exists, replay verdicts and one
trial measured against planned with its rendered frames as a filmstrip and a GIF) or a
batch folder (worst-case margins against each swept parameter, a status table) into that folder,
with `report.md` and a self-contained `report.html`. `draw_margins(run_dir)` draws the margin
figure alone. Matplotlib only (Agg); plans are read through `pivotspec.model`, never re-solved,
so neither Pyomo, CasADi nor CVXPY is imported (docs/report.md).
"""

from .build import HTML_FILE, MD_FILE, Report, draw_margins, write_report
from .source import ReportInputError
from .style import FORMATS

__all__ = ["FORMATS", "HTML_FILE", "MD_FILE", "Report", "ReportInputError", "draw_margins", "write_report"]
