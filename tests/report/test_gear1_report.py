"""issue 11: the report of a solved gear-1 run (the shipped gear1-bilevel-mass spec), and of the
same run after a real replay (one floating-finger trial, seed 0): measured against planned, the
rendered frames as a filmstrip and a GIF, missing pieces drawn as far as they go, byte-identical
redraws. One module, so that `pytest --dist loadfile` solves gear 1 once for both."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from PIL import Image
from report_support import RUN_FIGURES, assert_links_exist, assert_png, assert_self_contained, assert_svg, cli

from pivotspec.report import write_report
from pivotspec.report.style import DOUBLE, SINGLE

WIDTHS = {"report-margins": DOUBLE, "report-forces": SINGLE, "report-motion": SINGLE, "report-filmstrip": DOUBLE}
REPLAY_FIGURES = {"report-replay": SINGLE, "report-replay-trial": SINGLE, "report-replay-filmstrip": DOUBLE}
GIF = "report-replay.gif"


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
    assert (
        "Certificate: certified" in md and "eps+*" in md and "finger margin*" in md and "name: gear1-bilevel-mass" in md
    )
    assert "No replay" in md  # no trials.json: said, not drawn

    svg = write_report(gear1_run, "svg")
    for path in svg.figures:
        assert_svg(path)
    assert_links_exist(svg.markdown)
    assert_self_contained(svg.html, len(RUN_FIGURES))


@pytest.fixture(scope="module")
def replayed(calibration_run, tmp_path_factory) -> Path:
    """A copy of the solved calibration run (gear 2, execution-limited) replayed by the CLI: one
    trial, seed 0, 6 frames, the default profile (read-only)."""
    folder = tmp_path_factory.mktemp("replayed")
    dest = folder / calibration_run.name
    shutil.copytree(calibration_run, dest)
    done = cli("replay", str(dest), "--trials", "1", "--seed", "0", "--workers", "1", "--frames", "6")
    assert done.returncode == 0, done.stdout + done.stderr
    return dest


def _verdict(run_dir: Path) -> str:
    """How the report labels the verdict of trial seed 0 (it pivots, as planned)."""
    r = json.loads((run_dir / "trials.json").read_text())["trials"][0]
    assert r["pivoted"], r
    return "as planned" if r["as_planned"] else f"pivoted, not as planned: {', '.join(r['misses'])}"


def _default_choice(run_dir: Path) -> str:
    r = json.loads((run_dir / "trials.json").read_text())["trials"][0]
    return (
        f"trial seed 0 ({'the first trial as planned' if r['as_planned'] else 'the first pivoted trial'}; "
        f"{_verdict(run_dir)})"
    )


@pytest.fixture
def copy_of(replayed, tmp_path) -> Path:
    dest = tmp_path / replayed.name
    shutil.copytree(replayed, dest)
    return dest


def _frames(run_dir: Path) -> list[dict]:
    return json.loads((run_dir / "trials.json").read_text())["trials"][0]["frames"]


def test_a_replayed_run_draws_the_trial_its_frames_and_a_gif(copy_of):
    report = write_report(copy_of, "png")
    names = [p.name for p in report.figures]
    assert names == [f"{n}.png" for n in RUN_FIGURES] + [
        "report-replay.png",
        "report-replay-trial.png",
        "report-replay-filmstrip.png",
        GIF,
    ]
    for name, width in REPLAY_FIGURES.items():
        assert_png(copy_of / f"{name}.png", width)
    with Image.open(copy_of / GIF) as gif:
        assert gif.format == "GIF" and gif.n_frames == len(_frames(copy_of)) == 6 and gif.info["loop"] == 0
        sizes, durations = set(), []
        for i in range(gif.n_frames):
            gif.seek(i)
            sizes.add(gif.size)
            durations.append(gif.info["duration"])
    assert len(sizes) == 1 and durations == [700] * 5 + [2100]
    links = assert_links_exist(report.markdown)
    assert {"report-replay-trial.png", "report-replay-filmstrip.png", GIF} <= set(links)
    assert set(links) <= {p.name for p in report.figures}  # report.md links the figures only, each of them
    md = report.markdown.read_text()
    assert _default_choice(copy_of) in md
    assert_self_contained(report.html, len(names))
    assert 'src="data:image/gif;base64,' in report.html.read_text()
    assert report.notes == []


def test_the_same_replay_drawn_twice_gives_byte_identical_svgs_and_gif(copy_of):
    first = write_report(copy_of, "svg")
    data = {p.name: p.read_bytes() for p in first.figures}
    for path in first.figures:
        if path.suffix == ".svg":
            assert_svg(path)
    again = write_report(copy_of, "svg")
    assert {p.name: p.read_bytes() for p in again.figures} == data
    assert first.html.read_bytes() == again.html.read_bytes()


def test_missing_series_and_frames_are_drawn_as_far_as_they_go_with_a_note(copy_of):
    frames = _frames(copy_of)
    (copy_of / "replay" / "trial-0.json").unlink()
    (copy_of / frames[2]["file"]).unlink()
    notes = " | ".join(write_report(copy_of, "png").notes)
    assert (
        "trial-0.json: cannot read the trial's time series" in notes
        and f"cannot read 1 of the 6 frames of trial seed 0, left out: {frames[2]['file']}" in notes
    )
    assert not (copy_of / "report-replay-trial.png").exists()
    with Image.open(copy_of / GIF) as gif:
        assert gif.n_frames == 5  # the frames that are there
    assert_links_exist(copy_of / "report.md")
    md = (copy_of / "report.md").read_text()
    assert "cannot read the trial's time series" in md and "report-replay-trial" not in md

    shutil.rmtree(copy_of / "replay")
    for stale in ("report-replay-filmstrip.png", GIF):
        (copy_of / stale).unlink()
    done = cli("report", str(copy_of))  # the CLI prints the notes and exits 0
    assert done.returncode == 0 and "Traceback" not in done.stderr, done.stderr
    said = " ".join(done.stderr.split())
    assert "note:" in said and "cannot read the trial's time series" in said and "cannot read 6 of the 6 frames" in said
    assert not (copy_of / GIF).exists() and not (copy_of / "report-replay-filmstrip.png").exists()
    assert_links_exist(copy_of / "report.md")
    assert (copy_of / "report-replay.png").exists()  # the verdict counts need trials.json only


def test_trial_option_chooses_a_seed_and_an_unknown_one_exits_2(copy_of, gear1_run, tmp_path):
    done = cli("report", str(copy_of), "--trial", "0", "--format", "svg")
    assert done.returncode == 0, done.stderr
    assert f"trial seed 0 (--trial 0; {_verdict(copy_of)})" in (copy_of / "report.md").read_text()
    done = cli("report", str(copy_of), "--trial", "7")
    assert (
        done.returncode == 2
        and "--trial 7: no trial with that seed (seeds: 0)" in done.stderr
        and "Traceback" not in done.stderr
    )
    plain = Path(shutil.copytree(gear1_run, tmp_path / "plain"))
    done = cli("report", str(plain), "--trial", "0")
    assert done.returncode == 2 and "no trials.json" in done.stderr and "Traceback" not in done.stderr


def test_a_batch_folder_draws_the_trial_of_its_first_replayed_variant(replayed, tmp_path):
    shutil.copytree(replayed, tmp_path / "batch" / replayed.name)
    report = write_report(tmp_path / "batch", "png")
    assert report.kind == "batch"
    assert [p.name for p in report.figures] == [
        "report-replay.png",
        "report-replay-trial.png",
        "report-replay-filmstrip.png",
        GIF,
    ]
    assert_png(report.figures[1], SINGLE)
    md = report.markdown.read_text()
    assert f"the first replayed variant, {replayed.name}" in md and _default_choice(replayed) in md
    assert_links_exist(report.markdown)
    assert_self_contained(report.html, len(report.figures))


def test_malformed_file_names_in_trials_json_are_notes_not_tracebacks(copy_of):
    data = json.loads((copy_of / "trials.json").read_text())
    data["trials"][0] |= {"series": 5, "frames": "replay/trial-0-frame-0.png"}
    (copy_of / "trials.json").write_text(json.dumps(data))
    report = write_report(copy_of, "png")
    notes = " | ".join(report.notes)
    assert "cannot read the trial's time series" in notes and '"frames" is not a list' in notes
    assert [p.name for p in report.figures][-1] == "report-replay.png"  # the counts only
