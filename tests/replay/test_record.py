"""The MCAP recording reads back with the `mcap` reader: topics, schemas, encodings, counts, times."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from collections import Counter

from mcap.reader import make_reader

from pivotspec.replay import Perturbation, TrialSpec, run_trial
from pivotspec.replay.record import TOPICS

HZ = 50.0


def test_recording_reads_back(calibration_run, profile, tmp_path):
    path = tmp_path / "trial.mcap"
    # a dropped part: a short replay with judge events
    r = run_trial(
        TrialSpec(
            plan_json=calibration_run.plan_json,
            seed=0,
            finger="floating",
            profile=profile,
            perturbation=Perturbation(withdraw_at_deg=20.0),
            record=str(path),
            record_hz=HZ,
        )
    )
    with open(path, "rb") as fh:
        reader = make_reader(fh)
        summary = reader.get_summary()
        channels = {ch.topic: ch for ch in summary.channels.values()}
        assert set(channels) == set(TOPICS.values())
        schemas = {t: summary.schemas[ch.schema_id] for t, ch in channels.items()}
        expected = {
            "/tf": ("foxglove.FrameTransforms", "protobuf", "protobuf"),
            "/scene": ("foxglove.SceneUpdate", "protobuf", "protobuf"),
            "/forces": ("pivotspec.ContactForces", "jsonschema", "json"),
            "/knot": ("pivotspec.Knot", "jsonschema", "json"),
            "/judge": ("pivotspec.JudgeEvent", "jsonschema", "json"),
        }
        for topic, (name, schema_encoding, encoding) in expected.items():
            assert (schemas[topic].name, schemas[topic].encoding, channels[topic].message_encoding) == (
                name,
                schema_encoding,
                encoding,
            )
        counts = Counter()
        times: dict[str, list[int]] = {}
        judge = []
        for schema, channel, message in reader.iter_messages():
            counts[channel.topic] += 1
            times.setdefault(channel.topic, []).append(message.log_time)
            if channel.topic == "/judge":
                judge.append(json.loads(message.data))
            if channel.topic == "/forces" and counts["/forces"] == 10:
                forces = json.loads(message.data)
                assert set(forces["planned"]) == {"finger", "f_nA", "f_nB"} and set(forces["measured"]) == {
                    "finger",
                    "wall",
                    "floor",
                }
    samples = int(r["sim_time"] * HZ)
    for topic in ("/tf", "/forces", "/knot"):
        assert abs(counts[topic] - samples) <= 1, (topic, counts[topic], samples)
    assert counts["/scene"] == counts["/tf"] + 1  # the static scene, then one force-arrow update per sample
    # log times are simulated time: the last sample is at the end of the replay, not the wall clock
    assert max(times["/tf"]) <= r["sim_time"] * 1e9 and max(times["/tf"]) > (r["sim_time"] - 2 / HZ) * 1e9
    assert [e["kind"] for e in judge[:-1]] == [e["kind"] for e in r["events"]]
    assert judge[-1]["kind"] == "failure:dropped"


def test_an_interrupted_recording_leaves_the_previous_one_whole(gear1_copy, tmp_path):
    """SIGINT in the middle of a recorded trial: exit 130, the recording already at the path is
    untouched and no temporary is left (the MCAP was written in place, truncating the old one)."""
    target = tmp_path / "recordings" / "trial.mcap"
    target.parent.mkdir()
    target.write_bytes(b"the previous recording")
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "pivotspec",
            "replay",
            str(gear1_copy),
            "--trials",
            "1",
            "--workers",
            "1",
            "--record",
            str(target),
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 120
    while not list(target.parent.glob(".trial.mcap.*")):  # the trial has started recording
        assert proc.poll() is None and time.monotonic() < deadline, (
            proc.stderr.read() if proc.poll() is not None else "timeout"
        )
        time.sleep(0.01)
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=60) == 130, proc.stderr.read()
    assert target.read_bytes() == b"the previous recording"
    assert sorted(p.name for p in target.parent.iterdir()) == ["trial.mcap"]


def test_record_into_a_folder_is_refused_before_any_trial(gear1_copy, tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "pivotspec", "replay", str(gear1_copy), "--record", str(tmp_path)],
        check=False,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert (
        result.returncode == 2
        and f"--record {tmp_path}: is a folder; expected a file name (an MCAP file path" in result.stderr
    ), result.stderr  # was IsADirectoryError after the trials
    assert not (gear1_copy / "trials.json").exists()
