"""The judge on real replays (floating finger unless said): a calibration plan pivots as planned at
its planned mass with both fingers, and sabotaged replays fail, each with its own reason. Synthetic
sequences test every reason and threshold (test_judge_synthetic.py)."""

from __future__ import annotations

import pytest

from pivotspec.replay import Perturbation, TrialSpec, run_trial


def _trial(run, profile, **pert) -> dict:
    return run_trial(
        TrialSpec(
            plan_json=run.plan_json, seed=0, finger="floating", profile=profile, perturbation=Perturbation(**pert)
        )
    )


@pytest.mark.parametrize("finger", ["floating", "iiwa"])
def test_a_calibration_plan_pivots_as_planned_at_its_planned_mass(calibration_run, profile, finger):
    """The calibration's own result (benchmarks/calibrate_replay.py, docs/replay.md): both fingers
    pivot gear 2's execution-limited bilevel plan with the shipped default profile, as planned: the
    finger force within the judge's tolerance and the plan's timeline kept."""
    r = run_trial(TrialSpec(plan_json=calibration_run.plan_json, seed=0, finger=finger, profile=profile))
    assert r["pivoted"] and r["as_planned"], (r["events"], r["misses"])
    assert r["reason"] is None and r["time_of_failure"] is None and r["misses"] == []
    assert r["theta_max_deg"] >= 90 - profile.judge.goal_tolerance_deg
    assert r["settled_at"] == pytest.approx(r["time_to_goal"] + profile.judge.hold_time, abs=0.002)
    ff = r["finger_force"]
    assert ff["within_tolerance"], ff
    assert ff["rms_relative"] <= profile.judge.force_rms_tolerance
    assert ff["peak_error"] <= profile.judge.force_peak_tolerance
    assert r["timeline"]["within_tolerance"], r["timeline"]
    assert r["drive"]["peak"] >= r["drive"]["rms"] > 0
    assert r["true_params"]["mass"] == pytest.approx(0.1)


def test_a_fingertip_that_cannot_roll_slides_down_the_face(calibration_run, profile):
    """Why the calibrated tip is 1 mm: a 4 mm sphere on prismatic axes moves its contact point
    r dtheta along the face while it sticks, and the judge sees the finger below the plan's p_y."""
    r = _trial(calibration_run, profile.model_copy(update={"fingertip_radius": 0.004}))
    assert not r["pivoted"] and r["reason"] == "finger_slipped"
    assert r["events"][0]["detail"].startswith("down:"), r["events"]
    assert r["p_y"]["peak_error"] > profile.judge.slip_tolerance


def test_withdrawn_finger_fails_with_finger_lost(gear1_run, profile):
    r = _trial(gear1_run, profile, withdraw_at_deg=0.0)
    assert not r["pivoted"] and not r["as_planned"]
    assert r["reason"] == "finger_lost"
    assert r["time_of_failure"] < 0.1 and r["theta_max_deg"] < 1.0


def test_dropped_part_fails_with_dropped(calibration_run, profile):
    r = _trial(calibration_run, profile, withdraw_at_deg=40.0)
    assert not r["pivoted"]
    assert r["reason"] == "dropped"
    kinds = [e["kind"] for e in r["events"]]
    assert kinds[:2] == ["finger_lost", "fell_back"]
    assert r["theta_max_deg"] == pytest.approx(40.0, abs=1.0)


def test_low_finger_friction_fails_with_finger_slipped(gear1_run, profile):
    r = _trial(gear1_run, profile, mu={"finger": 0.05})
    assert not r["pivoted"]
    assert r["reason"] == "finger_slipped" and r["events"][0]["detail"].startswith("up:"), r["events"]
    assert r["true_params"]["mu_finger"] == pytest.approx(0.05)
    assert r["theta_max_deg"] < 2.0
