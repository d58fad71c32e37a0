"""Seeded trials: same seed, same result in any process; different seeds differ; the CLI."""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
import typing

import pytest
from replay_support import STABLE
from typer.testing import CliRunner

from pivotspec.cli import app
from pivotspec.outputfiles import umask_mode
from pivotspec.replay import Perturbation, run_specs, trial_specs

NOISY = Perturbation(mu_noise=0.1, force_noise=0.05)


def _stable(result: dict) -> dict:
    return {k: result[k] for k in STABLE}


def test_same_seed_same_result_across_processes_and_seeds_differ(gear1_run, profile):
    specs = trial_specs(gear1_run, 2, 11, "floating", profile, NOISY)
    here, _ = run_specs(specs, workers=1)
    again, _ = run_specs([specs[0], specs[1], specs[0]], workers=2)  # other processes, other order
    assert [_stable(r) for r in again] == [_stable(here[0]), _stable(here[1]), _stable(here[0])]
    a, b = here
    assert a["seed"] == 11 and b["seed"] == 12
    assert a["true_params"] != b["true_params"]
    assert (a["sim_time"], a["finger_force"]["rms_error"]) != (b["sim_time"], b["finger_force"]["rms_error"])


def _cli(*args: str):
    return CliRunner().invoke(app, list(args))


def test_replay_command_writes_trials_json(gear1_copy):
    res = _cli(
        "replay",
        str(gear1_copy),
        "--trials",
        "2",
        "--seed",
        "5",
        "--mu-noise",
        "0.05",
        "--force-noise",
        "0.02N",
        "--workers",
        "2",
    )
    assert res.exit_code == 0, res.output
    data = json.loads((gear1_copy / "trials.json").read_text())
    assert (gear1_copy / "trials.json").stat().st_mode & 0o777 == umask_mode(directory=False)  # was mkstemp's 0600
    assert data["format"] == "pivotspec-trials/2"
    assert [t["seed"] for t in data["trials"]] == [5, 6]
    for t in data["trials"]:
        assert {
            "seed",
            "pivoted",
            "as_planned",
            "misses",
            "reason",
            "time_of_failure",
            "settled_at",
            "true_params",
            "finger_force",
            "timeline",
            "drive",
            "events",
        } <= set(t)
        assert isinstance(t["pivoted"], bool) and isinstance(t["as_planned"], bool) and isinstance(t["misses"], list)
    s = data["summary"]
    assert s["trials"] == 2 and s["pivoted"] == sum(t["pivoted"] for t in data["trials"])
    assert s["as_planned"] == sum(t["as_planned"] for t in data["trials"])
    assert {"pivoted_rate", "reasons", "misses", "drive_rms_median", "drive_peak_max"} <= set(
        s
    ) and "successes" not in s
    assert "pivoted" in res.output and "as planned" in res.output
    assert not list(gear1_copy.glob(".trials.*"))  # no temporary file left


def test_uncertified_plan_is_refused_unless_forced(gear1_copy):
    cert = gear1_copy / "certificate.json"
    data = json.loads(cert.read_text())
    data["verdict"] = "failed"
    cert.write_text(json.dumps(data))
    res = _cli("replay", str(gear1_copy), "--trials", "1", "--true-mu", "finger=0.05")
    assert res.exit_code == 2
    assert "not certified" in res.output and "--force" in res.output
    res = _cli("replay", str(gear1_copy), "--trials", "1", "--true-mu", "finger=0.05", "--force", "--workers", "1")
    assert res.exit_code == 0, res.output
    assert json.loads((gear1_copy / "trials.json").read_text())["trials"][0]["reason"] == "finger_slipped"


def test_bad_input_exits_2_with_a_message(gear1_copy, tmp_path):
    cases = [
        ((str(tmp_path / "missing"),), "not a run directory"),
        ((str(gear1_copy), "--true-mass", "3 parsec"), "--true-mass"),
        ((str(gear1_copy), "--true-mu", "glue=0.3"), "--true-mu"),
        ((str(gear1_copy), "--true-com", "1mm"), "--true-com"),
        ((str(gear1_copy), "--finger", "tentacle"), "--finger"),
        ((str(gear1_copy), "--profile", "nope"), "no replay profile"),
        ((str(gear1_copy), "--seed", "-1"), "--seed"),  # was numpy's ValueError traceback: seeds are >= 0
        # non-finite values ran and wrote NaN into trials.json; 1e308 overflowed the inertia (a traceback)
        ((str(gear1_copy), "--true-mass", "inf"), "true mass: expected a finite number, got inf"),
        ((str(gear1_copy), "--true-mass", "-1"), "true mass: expected a number > 0 kg, got -1.0"),
        ((str(gear1_copy), "--true-mu", "wall=inf"), "true mu wall: expected a finite number"),
        ((str(gear1_copy), "--mu-noise", "inf"), "friction noise: expected a finite number"),
        ((str(gear1_copy), "--force-noise", "nan"), "force noise: expected a finite number"),
        ((str(gear1_copy), "--true-com", "1e308,0"), "--true-com: the shifted CoM"),
        ((str(gear1_copy), "--true-com", "0,1m"), "lies outside the part"),
        ((str(gear1_copy), "--frames", "61"), "--frames"),  # 2e7 frames took over a minute and 1 GB
    ]
    for args, expected in cases:
        res = _cli("replay", *args)
        assert res.exit_code == 2, (args, res.output)
        assert expected in res.output, (args, res.output)
    (gear1_copy / "plan.json").write_text('{"status": "optimal"}')
    res = _cli("replay", str(gear1_copy))
    assert res.exit_code == 2 and "not a pivotspec plan" in res.output


TAMPERED = {  # a hand edit of plan.json that types check but its spec does not fit -> the reader's words
    "a knot short": (lambda d: d["knots"]["theta"].pop(), "knots.theta has 60 entries"),
    "another kind": (lambda d: d["mpec"].update(uncertainty="com"), "mpec.uncertainty is 'com'"),
    "a bad spec": (lambda d: d["spec"]["contacts"]["finger"].update(mu=-1.0), "spec.contacts.finger.mu"),
}


@pytest.mark.parametrize("tamper", list(TAMPERED))
def test_a_tampered_plan_gets_the_readers_error_in_replay_and_report(gear1_copy, tamper):
    """replay (forced past the stale certificate) and report read a plan through `model.plan_problem`:
    exit 2 with its message, before anything is simulated or drawn (no traceback)."""
    edit, message = TAMPERED[tamper]
    path = gear1_copy / "plan.json"
    doc = json.loads(path.read_text())
    edit(doc)
    path.write_text(json.dumps(doc))
    for command in (
        ("replay", str(gear1_copy), "--force", "--trials", "1", "--frames", "0"),
        ("report", str(gear1_copy)),
    ):
        res = _cli(*command)
        output = " ".join(res.output.split())  # the console wraps long lines
        assert res.exit_code == 2 and message in output, (command, res.output)
        assert res.exception is None or isinstance(res.exception, SystemExit), res.exception
    assert not (gear1_copy / "trials.json").exists()


def test_a_bad_replay_profile_names_its_lines(gear1_copy, tmp_path):
    """A replay profile is read as a spec is: every problem with its file, line and field (it was
    the first pydantic error, without a line; a FIFO hung it, /dev/zero was a MemoryError)."""
    profile = tmp_path / "mine.yaml"
    profile.write_text("engine:\n  timestep: 0.001\njudge: {fall_deg: -5, bogus: 1}\n")
    res = _cli("replay", str(gear1_copy), "--profile", str(profile))
    assert res.exit_code == 2, res.output
    lines = res.output.splitlines()
    assert f"error {profile}:2:3: engine.timestep: unknown field 'timestep'; expected one of: time_step" in lines[0]
    assert any(f"{profile}:3:" in line and "judge.bogus: unknown field 'bogus'" in line for line in lines), res.output
    (tmp_path / "dev.yaml").symlink_to("/dev/zero")
    res = _cli("replay", str(gear1_copy), "--profile", str(tmp_path / "dev.yaml"))
    assert res.exit_code == 2 and "is a character device; expected a regular replay profile" in res.output, res.output


def test_replay_does_not_import_the_solver_stack(gear1_dir):
    code = (
        "import sys; import pivotspec.replay, pivotspec.replay.record, pivotspec.replay.trial; from "
        "pivotspec.replay import load_run; "
        f"load_run(__import__('pathlib').Path({str(gear1_dir)!r})); "
        "bad = [m for m in ('pyomo', 'casadi', 'cvxpy', 'pivotspec.compile', 'pivotspec.solve', "
        "'pivotspec.check') if m in sys.modules]; "
        "print(bad); assert not bad"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_a_recording_never_replaces_a_fifo(gear1_copy, tmp_path):
    """`--record` onto a FIFO (or a device: /dev/null became a file) exits 2 before any trial."""
    fifo = tmp_path / "trial.mcap"
    os.mkfifo(fifo)
    res = _cli("replay", str(gear1_copy), "--record", str(fifo))
    assert res.exit_code == 2 and f"--record {fifo}: is not a regular file" in res.output, res.output
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode) and not (gear1_copy / "trials.json").exists()


def test_the_frames_option_and_the_library_share_one_limit(gear1_run, profile):
    from pivotspec.cli.replay import replay_command
    from pivotspec.replay.trials import MAX_FRAMES, replay_run

    assert typing.get_type_hints(replay_command, include_extras=True)["frames"].__metadata__[0].max == MAX_FRAMES
    with pytest.raises(ValueError, match=f"frames: expected 0 to {MAX_FRAMES}"):
        replay_run(gear1_run, 1, 0, "floating", profile, Perturbation(), frames=MAX_FRAMES + 1)


def test_a_certificate_vouches_only_for_the_plan_it_checked(gear1_copy):
    """replay trusted any certificate.json: one left from before plan.json was edited, or a
    hand-written {"verdict": "certified"}. The certificate names its plan by `Plan.digest()`."""
    from pivotspec.replay import load_run

    plan_file, cert_file = gear1_copy / "plan.json", gear1_copy / "certificate.json"
    doc = json.loads(plan_file.read_text())
    plan_file.write_text(json.dumps(doc, indent=4, sort_keys=True))  # the same plan, written otherwise
    assert load_run(gear1_copy).verdict == "certified"
    doc["knots"]["f_nP"][5] *= 1.001
    plan_file.write_text(json.dumps(doc))
    assert load_run(gear1_copy).verdict.startswith("stale")
    res = _cli("replay", str(gear1_copy), "--trials", "1")
    assert res.exit_code == 2 and "certificate.json was made for another plan.json" in res.output, res.output
    cert_file.write_text('{"verdict": "certified"}')
    assert load_run(gear1_copy).verdict.startswith("stale")


def test_the_summary_counts_both_verdicts_the_reasons_and_the_misses():
    from pivotspec.replay import summarize

    def record(pivoted, as_planned, misses, reason, rms, peak, rel=0.1):
        return {
            "pivoted": pivoted,
            "as_planned": as_planned,
            "misses": misses,
            "reason": reason,
            "sim_time": 2.0,
            "wall_time": 1.0,
            "finger_force": {"rms_relative": rel, "within_tolerance": rel <= 0.15},
            "drive": {"rms": rms, "peak": peak},
        }

    results = [
        record(True, True, [], None, 0.2, 1.0),
        record(True, False, ["force_peak", "timeline"], None, 0.4, 3.0),
        record(True, False, ["timeline"], None, 0.3, 2.0),
        record(False, False, [], "finger_lost", float("nan"), 0.0, float("nan")),
    ]
    s = summarize(results, 5.0, 2)
    assert (s["trials"], s["pivoted"], s["as_planned"], s["pivoted_rate"]) == (4, 3, 1, 0.75)
    assert s["reasons"] == {"finger_lost": 1} and s["misses"] == {"force_peak": 1, "timeline": 2}
    assert (
        s["drive_rms_median"] == pytest.approx(0.3) and s["drive_peak_max"] == 3.0
    )  # the trial without contact has no drive
    assert s["finger_force_rms_relative_median"] == pytest.approx(0.1) and s["finger_force_within_tolerance"] == 3
    assert s["sim_seconds_per_wall_second_per_core"] == 2.0 and (s["wall_time"], s["workers"]) == (5.0, 2)
    assert not {"successes", "success_rate"} & set(s)


def test_the_report_reads_the_format_the_replay_writes():
    from pivotspec.replay.trials import TRIALS_FORMAT
    from pivotspec.report.source import TRIALS_FORMAT as READ

    assert READ == TRIALS_FORMAT == "pivotspec-trials/2"
