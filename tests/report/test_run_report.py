"""issue 11 on peg-2 runs: contact bounds, determinism, formats, failed runs, bad run directories,
replays and batches (folders of run directories, with or without `pivotspec batch`'s summary.json)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from report_support import (
    ROOT,
    RUN_FIGURES,
    assert_links_exist,
    assert_png,
    assert_self_contained,
    assert_svg,
    cli,
    solve,
)

from pivotspec.model import uncertainty_sets
from pivotspec.report import write_report
from pivotspec.report.runfigures import contact_bounds
from pivotspec.report.source import load_run
from pivotspec.report.style import DOUBLE


@pytest.fixture
def copy_of(peg2_run, tmp_path):
    """A scratch copy of the solved peg2 run directory (tests that damage or add files)."""
    dest = tmp_path / peg2_run.name
    shutil.copytree(peg2_run, dest)
    return dest


def test_the_margin_is_the_least_contact_or_cap_bound_at_every_knot(peg2_run):
    """The drawn bounds are the LP's own: where the LP is feasible its optimum is min over the rows
    with a > 0 of b/a (rows A, B, cap), so the bounds drawn and the margin drawn must agree."""
    run = load_run(peg2_run)
    for u in uncertainty_sets():
        bounds = contact_bounds(run.prob, run, u)
        for m in u.margins:
            margin = np.array([np.nan if v is None else v for v in run.plan.margins.of(m.field)])
            least = np.nanmin(np.vstack([b for b in bounds[m.field].values()]), axis=0)
            ok = np.isfinite(margin)
            assert ok.any()
            np.testing.assert_allclose(margin[ok], least[ok], rtol=1e-9, atol=1e-12, err_msg=m.field)
            assert {"A", "B"} <= set(bounds[m.field]), m.field


def test_the_same_run_drawn_twice_gives_byte_identical_svgs(copy_of):
    """Once in this process, once by the CLI in another one (hash seeds and ids differ between processes)."""
    first = {p.name: p.read_bytes() for p in write_report(copy_of, "svg").figures}
    assert cli("report", str(copy_of), "--format", "svg").returncode == 0
    second = {name: (copy_of / name).read_bytes() for name in first}
    assert first == second and len(first) == len(RUN_FIGURES)
    for data in first.values():
        assert b"<dc:date>" not in data and b"Matplotlib v" not in data


def test_the_cli_draws_pdf_without_dates_and_the_html_inlines_pngs(copy_of):
    done = cli("report", str(copy_of), "--format", "pdf")
    assert done.returncode == 0, done.stderr
    for name in RUN_FIGURES:
        data = (copy_of / f"{name}.pdf").read_bytes()
        assert data.startswith(b"%PDF") and b"CreationDate" not in data
    assert "wrote" in done.stdout and "No replay" in done.stderr
    assert_links_exist(copy_of / "report.md")
    assert_self_contained(copy_of / "report.html", len(RUN_FIGURES))


def test_a_failed_run_is_drawn_as_far_as_it_goes_and_says_it_failed(tmp_path):
    """compile-solve of an infeasible spec (f_u below what the pivot needs) draws its margin figure;
    the report draws the last iterate and says the solve failed."""
    spec = tmp_path / "infeasible.yaml"
    spec.write_text(
        "pivotspec: 1\nextends: "
        + str(ROOT / "specs/peg2-bilevel-mass.yaml")
        + "\nname: peg2-infeasible\ntask: {limits: {f_u: 0.8 N}}\n"
    )
    solved = cli("compile-solve", str(spec), "--out", str(tmp_path / "runs"), "--no-check")
    assert solved.returncode == 1 and "solve failed" in solved.stderr, solved.stdout + solved.stderr
    (path,) = (tmp_path / "runs").iterdir()
    assert_png(path / "report-margins.png", DOUBLE)  # drawn by compile-solve, failed or not
    assert json.loads((path / "plan.json").read_text())["status"] == "infeasible"
    done = cli("report", str(path))
    assert done.returncode == 0, done.stderr
    assert "solve failed" in done.stderr
    md = (path / "report.md").read_text()
    assert "SOLVE FAILED: status infeasible" in md and "not a plan" in md and "Not checked" in md
    for name in RUN_FIGURES:
        assert_png(path / f"{name}.png", DOUBLE if name in ("report-margins", "report-filmstrip") else 3.5)
    assert_self_contained(path / "report.html", len(RUN_FIGURES))


def test_compile_solve_no_figures_draws_nothing_and_loads_no_matplotlib(tmp_path):
    done = subprocess.run(
        [
            sys.executable,
            "-X",
            "importtime",
            "-m",
            "pivotspec",
            "compile-solve",
            "specs/peg2-benchmark.yaml",
            "--out",
            str(tmp_path),
            "--no-check",
            "--no-figures",
        ],
        check=False,
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert "matplotlib" not in done.stderr
    (path,) = tmp_path.iterdir()
    assert (path / "plan.json").is_file() and not list(path.glob("report-*"))


def test_the_report_and_the_cli_help_import_what_they_should():
    """pivotspec.report reads plans through pivotspec.model: no solver, compiler or checker; the
    CLI's help loads no matplotlib."""
    code = (
        "import sys, pivotspec.report; print(sorted(m for m in ('pyomo', 'casadi', 'cvxpy', 'pivotspec.compile', "
        "'pivotspec.solve', 'pivotspec.check') if m in sys.modules))"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], check=False, capture_output=True, text=True, cwd=ROOT, timeout=120
    )
    assert done.stdout.strip() == "[]", done.stdout + done.stderr
    helped = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "pivotspec", "--help"],
        check=False,
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert helped.returncode == 0 and "report" in helped.stdout and "matplotlib" not in helped.stderr


@pytest.mark.parametrize(
    "damage, message",
    [
        (lambda d: (d / "plan.json").unlink(), "no plan.json"),
        (lambda d: (d / "plan.json").write_text((d / "plan.json").read_text()[:5000]), "not valid JSON"),
        (lambda d: (d / "certificate.json").write_text('{"verdict": 3}'), "certificate.json"),
        (lambda d: (d / "trials.json").write_text("[1, 2]"), "trials.json"),
        # a replay of before the two verdicts: refused by its format, not read as if it had them
        (
            lambda d: (d / "trials.json").write_text(json.dumps(trials(1, {}) | {"format": "pivotspec-trials/1"})),
            "trials.json: format 'pivotspec-trials/1': expected 'pivotspec-trials/2'",
        ),
        (
            lambda d: (d / "trials.json").write_text(
                json.dumps({"format": "pivotspec-trials/2", "trials": [{"seed": 0, "success": True}]})
            ),
            '"pivoted": true|false',
        ),
        (
            lambda d: (d / "plan.json").write_text(
                (d / "plan.json").read_text().replace('"theta": [', '"theta": [0.1, ', 1)
            ),
            "knots.theta has",
        ),
    ],
)
def test_a_run_directory_with_missing_or_broken_pieces_exits_2_with_a_clear_message(copy_of, damage, message):
    damage(copy_of)
    done = cli("report", str(copy_of))
    assert done.returncode == 2, done.stdout + done.stderr
    assert message in done.stderr and "Traceback" not in done.stderr
    assert not (copy_of / "report.md").exists()


def test_bad_format_and_missing_folder_exit_2(copy_of, tmp_path):
    (tmp_path / "empty").mkdir()
    for args, message in (
        ([str(copy_of), "--format", "gif"], "expected one of png, svg, pdf"),
        ([str(tmp_path / "nothing")], "no such directory"),
        ([str(tmp_path / "empty")], "neither a run directory"),
    ):
        done = cli("report", *args)
        assert done.returncode == 2 and message in done.stderr and "Traceback" not in done.stderr


def trials(pivoted: int, failures: dict[str, int], as_planned: int = 0) -> dict:
    """trials.json as `pivotspec replay` writes it (the fields the report reads): `pivoted` trials,
    the first `as_planned` of them as planned, the others missing the timeline."""
    rows = [
        {
            "seed": i,
            "pivoted": True,
            "as_planned": i < as_planned,
            "misses": [] if i < as_planned else ["timeline"],
            "reason": None,
            "time_of_failure": None,
            "true_params": {"mass": 0.085},
        }
        for i in range(pivoted)
    ]
    for reason, n in failures.items():
        rows += [
            {
                "seed": 100 + len(rows),
                "pivoted": False,
                "as_planned": False,
                "misses": [],
                "reason": reason,
                "time_of_failure": 1.0,
                "true_params": {"mass": 0.085},
            }
        ] * n
    return {
        "format": "pivotspec-trials/2",
        "trials": rows,
        "summary": {"trials": len(rows), "pivoted": pivoted, "as_planned": min(as_planned, pivoted)},
    }


def test_a_replayed_run_draws_its_verdict_counts(copy_of):
    (copy_of / "trials.json").write_text(json.dumps(trials(7, {"dropped": 2, "timeout": 1}, as_planned=4)))
    report = write_report(copy_of, "png")
    assert (copy_of / "report-replay.png") in report.figures
    assert_png(copy_of / "report-replay.png", 3.5)
    assert "No replay" not in report.markdown.read_text()
    assert_self_contained(report.html, len(RUN_FIGURES) + 1)


@pytest.fixture(scope="module")
def batch_dir(peg2_run, tmp_path_factory) -> Path:
    """A folder of two run directories that differ in the planning mass (and a copy of the peg2 run)."""
    folder = tmp_path_factory.mktemp("batch")
    spec = "pivotspec: 1\nextends: " + str(ROOT / "specs/peg2-bilevel-mass.yaml") + "\nobject: {mass: 95 g}\n"
    heavy = solve(spec, tmp_path_factory.mktemp("heavy"))
    for run in (peg2_run, heavy):
        shutil.copytree(run, folder / run.name)
    return folder


def test_a_folder_of_runs_draws_margins_against_the_differing_field(batch_dir):
    report = write_report(batch_dir, "svg")
    assert report.kind == "batch"
    assert [p.name for p in report.figures] == ["report-sweep-object.mass.svg"]
    assert_svg(report.figures[0])
    md = report.markdown.read_text()
    assert "object.mass" in md and md.count("| peg2-bilevel-mass |") == 2 and "certified" in md
    assert "no summary.json" in md
    assert_links_exist(report.markdown)
    assert_self_contained(report.html, 1)


SHAPE = "/summary.json: expected"  # what follows the folder's path in the message
NO_ROWS = ": summary.json has no rows: nothing to draw"


@pytest.mark.parametrize("summary, message", [
    ('{"columns": 5, "rows": 3}', SHAPE),  # was an AttributeError traceback
    ('{"columns": ["name", "source", "status"], "rows": [1, "x"]}', SHAPE),  # was an AttributeError traceback
    ("[]", SHAPE),
    # said "no run directories and no rows in summary.json" beside two run directories
    ('{"columns": ["name", "source", "status"], "rows": []}', NO_ROWS),
])  # fmt: skip
def test_a_summary_json_that_cannot_be_drawn_exits_2(batch_dir, tmp_path, summary, message):
    """A hand-edited summary.json: the wrong shape, or no rows."""
    folder = tmp_path / "b"
    shutil.copytree(batch_dir, folder)
    (folder / "summary.json").write_text(summary)
    done = cli("report", str(folder))
    assert done.returncode == 2, done.stdout + done.stderr
    assert f"{folder}{message}" in done.stderr and "Traceback" not in done.stderr


def test_a_batch_summary_json_gives_the_swept_columns_and_rows(batch_dir, tmp_path):
    folder = tmp_path / "b"
    shutil.copytree(batch_dir, folder)
    runs = sorted(p.name for p in folder.iterdir() if (p / "plan.json").exists())
    cols = ["name", "source", "object.mass", "robustness.uncertainty", "status", "verdict", "reason", "run"]
    rows = [
        {
            "name": "v",
            "source": "s.yaml",
            "object.mass": json.loads((folder / r / "plan.json").read_text())["spec"]["object"]["mass"],
            "robustness.uncertainty": "mass",
            "status": "optimal",
            "verdict": "certified",
            "reason": "",
            "run": r,
        }
        for r in runs
    ]
    rows.append(
        {
            "name": "lost",
            "source": "s.yaml",
            "object.mass": 0.2,
            "robustness.uncertainty": "none",
            "status": "timeout",
            "verdict": None,
            "reason": "worker timed out",
            "run": "lost-0000000000",
        }
    )
    (folder / "summary.json").write_text(
        json.dumps({"format": "pivotspec-batch-summary/1", "columns": cols, "rows": rows})
    )
    (folder / runs[0] / "trials.json").write_text(json.dumps(trials(3, {"dropped": 1}, as_planned=2)))
    report = write_report(folder, "png")
    assert [p.name for p in report.figures] == ["report-sweep-object.mass.png", "report-replay.png"]
    assert_png(report.figures[0], DOUBLE)
    md = report.markdown.read_text()
    assert "| lost | benchmark |" in md and "timeout" in md and "worker timed out" in md
    assert "no summary.json" not in md
