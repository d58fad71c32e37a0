"""MPC in the replay (issue 27): real PyBullet and the real Planner on the calibration plan
(specs/exec/gear2-bilevel-mass.yaml), floating finger, latency 0 unless said otherwise.

The control period is PERIOD, not the plan's dt (0.1 s), so a trial re-plans about a dozen times
instead of 60 and the file stays within a few minutes on 2 cores."""

from __future__ import annotations

import json
from pathlib import Path

from mcap.reader import make_reader
from replay_support import STABLE
from typer.testing import CliRunner

from pivotspec.cli import app
from pivotspec.replay import MpcSettings, Perturbation, TrialSpec, run_trial
from pivotspec.replay.record import MPC_TOPIC

PERIOD = 0.5  # s
NOMINAL = Perturbation()
NOISY = Perturbation(mu_noise=0.1, force_noise=0.05)


def _trial(run, profile, control: MpcSettings | None, pert: Perturbation = NOMINAL, seed: int = 0, **extra) -> dict:
    return run_trial(
        TrialSpec(
            plan_json=run.plan_json,
            seed=seed,
            finger="floating",
            profile=profile,
            perturbation=pert,
            control=control,
            **extra,
        )
    )


def _mpc(**settings) -> MpcSettings:
    return MpcSettings(**({"period": PERIOD, "latency": "0"} | settings))


def _without_times(replans: list[dict]) -> list[dict]:
    return [{k: v for k, v in e.items() if k != "solve_time"} for e in replans]


def test_an_mpc_replay_is_deterministic_per_seed_with_latency_0(calibration_run, profile):
    """Two runs of one seed in one process (the second with the Planner already cached and warm
    from the first trial's solves) give the same trial and the same re-plans, but for wall times."""
    a, b = (_trial(calibration_run, profile, _mpc(), NOISY, seed=3) for _ in range(2))
    assert {k: a[k] for k in STABLE} == {k: b[k] for k in STABLE}
    assert _without_times(a["mpc"]["replans"]) == _without_times(b["mpc"]["replans"])
    s = a["mpc"]["summary"]
    assert s["count"] >= 5 and s["count"] == s["applied"] + s["failed"] + s["overrun"] and s["overrun"] == 0
    assert a["mpc"]["settings"] == {"period": PERIOD, "latency": "0", "time_limit": None}
    knots = [e["state"]["knot"] for e in a["mpc"]["replans"]]
    assert knots[0] > 0 and all(0 <= k < 60 for k in knots)
    assert all(e["outcome"] != "applied" or e["effective_at"] == e["t"] for e in a["mpc"]["replans"])  # latency 0


def test_a_push_mid_pivot_replans_from_the_new_contact_position(calibration_run, profile):
    """The finger pushed 1.5 mm up the face at 30 deg: the first re-plan after the push starts
    from a p_y about 1.5 mm above the one the same trial without the push re-plans from."""
    push = 1.5
    plain = _trial(calibration_run, profile, _mpc())
    pushed = _trial(calibration_run, profile, _mpc(), Perturbation(push_at_deg=30.0, push_mm=push))
    before = [e for e in plain["mpc"]["replans"] if e["theta_measured"] < 0.5236]
    assert before and _without_times(pushed["mpc"]["replans"][: len(before)]) == _without_times(
        before
    )  # the same until the push
    after, reference = pushed["mpc"]["replans"][len(before)], plain["mpc"]["replans"][len(before)]
    assert after["t"] == reference["t"]
    moved = 1e3 * (after["p_y_measured"] - reference["p_y_measured"])
    assert abs(moved - push) < 0.5, moved
    assert after["state"]["p_y"] == after["p_y_measured"]  # inside the face's admissible range: not clipped


def test_a_failed_resolve_keeps_the_previous_plan_and_says_so(calibration_run, profile):
    """IPOPT's wall-time limit so small that every re-solve stops: each re-plan is recorded as
    failed and kept the plan, so the trial is the open-loop trial of the same seed."""
    mpc = _trial(calibration_run, profile, _mpc(time_limit=1e-4))
    entries = mpc["mpc"]["replans"]
    assert entries and all(
        e["status"] != "optimal" and e["outcome"] == "failed" and e["effective_at"] is None for e in entries
    )
    assert all(e["t_plus"] is None and e["t_minus"] is None for e in entries)
    assert mpc["mpc"]["summary"]["failed"] == len(entries) and mpc["mpc"]["summary"]["applied"] == 0
    open_loop = _trial(calibration_run, profile, None)
    assert {k: mpc[k] for k in STABLE} == {k: open_loop[k] for k in STABLE} and "mpc" not in open_loop


def test_the_recording_has_one_mpc_message_per_replan(calibration_run, profile, tmp_path):
    path = tmp_path / "mpc.mcap"
    r = _trial(calibration_run, profile, _mpc(period=1.0), record=str(path), record_hz=20.0)
    with open(path, "rb") as fh:
        reader = make_reader(fh)
        summary = reader.get_summary()
        (channel,) = [ch for ch in summary.channels.values() if ch.topic == MPC_TOPIC]
        assert summary.schemas[channel.schema_id].name == "pivotspec.Replan" and channel.message_encoding == "json"
        messages = [(m.log_time, json.loads(m.data)) for _, ch, m in reader.iter_messages() if ch.topic == MPC_TOPIC]
    entries = r["mpc"]["replans"]
    assert len(messages) == len(entries) > 0
    for (log_time, msg), e in zip(messages, entries):
        assert log_time == round(e["t"] * 1e9) and msg["knot"] == e["state"]["knot"] and msg["outcome"] == e["outcome"]
        assert abs(msg["p_y_mm"] - 1e3 * e["state"]["p_y"]) < 1e-9


def _cli(*args: str):
    return CliRunner().invoke(app, list(args))


def test_the_replay_command_rejects_bad_control_options(calibration_dir):
    cases = [
        (("--control", "closed"), "--control: expected one of open, mpc, got 'closed'"),
        (("--control", "mpc", "--mpc-period", "0"), "--mpc-period: expected a number of seconds > 0, got 0.0"),
        (("--control", "mpc", "--mpc-period", "-1"), "--mpc-period: expected a number of seconds > 0"),
        (("--control", "mpc", "--mpc-period", "nan"), "--mpc-period: expected a number of seconds > 0"),
        (
            ("--control", "mpc", "--mpc-period", "7"),
            "--mpc-period: expected at most the plan's duration 6 s, got 7.0 s",
        ),
        (("--control", "mpc", "--mpc-latency", "fast"), "--mpc-latency: expected one of measured, 0, got 'fast'"),
        (("--mpc-period", "1"), "--mpc-period: only with --control mpc"),
        (("--mpc-latency", "0"), "--mpc-latency: only with --control mpc"),
    ]
    for args, expected in cases:
        res = _cli("replay", str(calibration_dir), *args)
        assert res.exit_code == 2, (args, res.output)
        assert expected in " ".join(res.output.split()), (args, res.output)
        assert "Traceback" not in res.output


def test_the_replay_command_prints_the_resolve_times_and_the_report_draws_them(calibration_dir, tmp_path):
    import shutil

    run_dir = tmp_path / calibration_dir.name
    shutil.copytree(calibration_dir, run_dir)
    res = _cli("replay", str(run_dir), "--control", "mpc", "--mpc-period", "1", "--mpc-latency", "0", "--frames", "0")
    assert res.exit_code == 0, res.output
    line = next(line for line in res.output.splitlines() if line.startswith("MPC: "))
    assert "solve time median" in line and "p95" in line and "max" in line and "period 1 s, latency 0" in line
    data = json.loads((run_dir / "trials.json").read_text())
    assert data["config"]["control"] == {"kind": "mpc", "period": 1.0, "latency": "0", "time_limit": None}
    assert data["summary"]["mpc"]["count"] == len(data["trials"][0]["mpc"]["replans"]) > 0
    series = json.loads((run_dir / data["trials"][0]["series"]).read_text())
    assert _without_times(series["mpc"]) == _without_times(data["trials"][0]["mpc"]["replans"])
    res = _cli("report", str(run_dir))
    assert res.exit_code == 0, res.output
    assert (run_dir / "report-replay-mpc.png").is_file() and "report-replay-mpc.png" in (
        run_dir / "report.md"
    ).read_text()


def test_the_study_replays_the_same_trials_open_loop_and_by_mpc(tmp_path):
    """--control open,mpc: one cell per controller on the same seeds, printed side by side, each
    with its intervals and its bilevel > benchmark test."""
    root = Path(__file__).resolve().parents[2]
    spec = tmp_path / "gear2-pair.yaml"  # the calibration plan and its benchmark: the trials run long enough to re-plan
    spec.write_text(
        f"pivotspec: 1\nextends: {root / 'specs/exec/gear2-bilevel-mass.yaml'}\nname: gear2-pair\n"
        "sweep:\n  robustness.uncertainty: [none, mass]\n"
    )
    res = _cli(
        "study",
        "mass-mismatch",
        str(spec),
        "--true-mass",
        "100g",
        "--trials",
        "1",
        "--fingers",
        "floating",
        "--profiles",
        "default",
        "--friction-levels",
        "",
        "--control",
        "open,mpc",
        "--mpc-period",
        "1",
        "--out",
        str(tmp_path / "runs"),
        "-j",
        "1",
    )
    assert res.exit_code == 0, res.output
    record = json.loads((tmp_path / "runs" / "mass-mismatch.json").read_text())
    assert record["config"]["controls"] == ["open", "mpc"] and record["config"]["mpc"]["latency"] == "0"
    cells = {(c["plan"], c["control"]): c for c in record["cells"]}
    assert sorted(cells) == [(0, "mpc"), (0, "open"), (1, "mpc"), (1, "open")]
    for i in (0, 1):
        assert (
            [o["seed"] for o in cells[(i, "open")]["outcomes"]]
            == [o["seed"] for o in cells[(i, "mpc")]["outcomes"]]
            == [0]
        )
        assert cells[(i, "mpc")]["replans"] > 0 and "replans" not in cells[(i, "open")]
    assert [t.get("control") for t in record["tests"]] == [None, "mpc"]
    assert [v["line"].split(":")[0] for v in record["verdicts"]] == [
        "gear2-pair exec floating default mu error 0.1",
        "gear2-pair exec floating default mpc mu error 0.1",
    ]
    text = " ".join(res.output.split())
    assert (
        "open: pivoted" in text
        and "mpc: pivoted" in text
        and "mpc: re-plans failed" in text
        and "MPC re-solves: " in text
    )
