"""issue 11: a replay stores each trial's measured-against-planned series and rendered frames in
replay/ beside trials.json (real PyBullet, the tiny renderer, the gear-1 plan's seed-0 trial)."""

from __future__ import annotations

import itertools
import json
import math
import shutil

import numpy as np
import pytest
from PIL import Image
from replay_support import STABLE

from pivotspec.mechanics import finger_force
from pivotspec.replay import Perturbation, ReplayProfile, load_run, replay_run
from pivotspec.replay.frames import FRAME_SIZE
from pivotspec.replay.series import SERIES_HZ, UNITS


@pytest.fixture(scope="module")
def replayed(calibration_dir, tmp_path_factory, profile):
    """A copy of the calibration run (conftest) replayed once (seed 0, no noise, 6 frames): (dir, trials.json)."""
    dest = tmp_path_factory.mktemp("frames") / calibration_dir.name
    shutil.copytree(calibration_dir, dest)
    payload = replay_run(load_run(dest), 1, 0, "floating", profile, Perturbation(), frames=6)
    return dest, payload


def _image(path) -> np.ndarray:
    with Image.open(path) as img:
        assert img.size == FRAME_SIZE and img.format == "PNG"
        return np.asarray(img.convert("RGB"), dtype=float)


def test_frames_decode_are_not_blank_and_show_the_part_turning(replayed):
    run_dir, payload = replayed
    record = json.loads((run_dir / "trials.json").read_text())["trials"][0]
    assert record == payload["trials"][0] and record["pivoted"], record["reason"]
    frames = record["frames"]
    assert len(frames) == 6  # a pivot: the start, 4 angles, the end (after the hold)
    images = [_image(run_dir / f["file"]) for f in frames]
    for img in images:
        assert img.std() > 20, "a frame looks blank"
    times, angles = [f["t"] for f in frames], [f["theta_deg"] for f in frames]
    assert times[0] == 0 and all(b > a for a, b in itertools.pairwise(times))
    assert all(b > a for a, b in itertools.pairwise(angles)) and angles[-1] > 80
    for a, b in itertools.pairwise(images):
        assert np.abs(a - b).mean() > 1.0, "two instants rendered the same picture"
    # the part (brown: red well above blue) leans over: its pixels' horizontal spread shrinks
    spread = [np.ptp(np.nonzero((img[:, :, 0] - img[:, :, 2]) > 60)[1]) for img in images]
    assert spread[-1] < 0.5 * spread[0], spread
    x0, x1, y0, y1 = frames[0]["extent"]
    assert x0 < 0 < x1 and y0 < 0 < y1  # the window holds the corner of wall and floor


def test_the_series_is_measured_against_planned_at_its_rate(replayed):
    run_dir, payload = replayed
    record = payload["trials"][0]
    data = json.loads((run_dir / record["series"]).read_text())
    assert data["format"] == "pivotspec-trial-series/1" and data["units"] == UNITS
    cols = {k: np.asarray(v) for k, v in data["columns"].items()}
    assert set(cols) == set(UNITS) and len({len(v) for v in cols.values()}) == 1
    t = cols["t"]
    assert np.all(np.diff(t) > 0) and np.median(np.diff(t)) == pytest.approx(1 / SERIES_HZ, abs=1e-3)
    assert t[-1] == pytest.approx(record["sim_time"], abs=2e-3)
    assert math.degrees(cols["theta"][-1]) == pytest.approx(record["theta_max_deg"], abs=0.5)
    # the judge tracks the same filtered finger force every step: the series' RMS error agrees with it
    planned_x, planned_y = finger_force(cols["theta"], cols["planned_f_nP"], cols["planned_f_tP"])
    window = t <= record["time_to_goal"]  # the judge tracks from first contact to the goal band, not in the hold
    err = np.hypot(cols["measured_finger_x"] - planned_x, cols["measured_finger_y"] - planned_y)[window]
    start = np.argmax(np.hypot(cols["measured_finger_x"], cols["measured_finger_y"]) > 0)
    # 50 Hz samples against the judge's every-step (1 kHz) sum, which the last 0.2 s of sharp force
    # transients weigh differently: close (measured 0.079 against 0.069 N), not equal; a force in
    # the wrong frame or with the wrong sign would be off by the force itself (about 1 N)
    assert np.sqrt(np.mean(err[start:] ** 2)) == pytest.approx(record["finger_force"]["rms_error"], rel=0.25)


def test_rendering_leaves_the_simulation_alone_and_a_new_replay_replaces_the_files(replayed):
    run_dir, payload = replayed
    profile = ReplayProfile.model_validate(payload["config"]["profile"])
    again = replay_run(load_run(run_dir), 1, 0, "floating", profile, Perturbation(), frames=0)
    first, second = payload["trials"][0], again["trials"][0]
    assert {k: first[k] for k in STABLE} == {k: second[k] for k in STABLE}
    assert "frames" not in second and second["series"] == "replay/trial-0.json"
    assert sorted(p.name for p in (run_dir / "replay").iterdir()) == ["trial-0.json"]  # the old frames are gone
    assert not [p for p in run_dir.iterdir() if p.name.startswith(".")]  # no scratch folder left
