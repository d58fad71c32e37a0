"""issue 11: the report of a solved gear-1 run (the shipped gear1-bilevel-mass spec)."""

from __future__ import annotations

import shutil
from pathlib import Path

from report_support import RUN_FIGURES, assert_links_exist, assert_png, assert_self_contained, assert_svg

from pivotspec.report import write_report
from pivotspec.report.style import DOUBLE, SINGLE

WIDTHS = {"report-margins": DOUBLE, "report-forces": SINGLE, "report-motion": SINGLE, "report-filmstrip": DOUBLE}


def test_a_gear1_report_has_every_file_decoding_linked_and_self_contained(gear1_run, tmp_path):
    gear1_run = Path(shutil.copytree(gear1_run, tmp_path / gear1_run.name))  # the session's run stays as solved
    report = write_report(gear1_run, "png")
    assert report.kind == "run" and not report.failed
    assert [p.name for p in report.figures] == [f"{n}.png" for n in RUN_FIGURES]
    for name in RUN_FIGURES:
        assert_png(gear1_run / f"{name}.png", WIDTHS[name])
    links = assert_links_exist(report.markdown)
    assert {f"{n}.png" for n in RUN_FIGURES} <= set(links)
    assert_self_contained(report.html, len(RUN_FIGURES))
    md = report.markdown.read_text()
    assert "Certificate: certified" in md and "eps+*" in md and "finger margin*" in md and "name: gear1-bilevel-mass" in md
    assert "No replay" in md  # no trials.json: said, not drawn

    svg = write_report(gear1_run, "svg")
    for path in svg.figures:
        assert_svg(path)
    assert_links_exist(svg.markdown)
    assert_self_contained(svg.html, len(RUN_FIGURES))
