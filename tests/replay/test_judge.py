"""The judge passes the gear-1 bilevel-mass plan at its planned mass (floating finger) with the
finger force tracking the plan, and fails sabotaged replays, each with its own reason."""

from __future__ import annotations

import pytest

from pivotspec.replay import Perturbation, TrialSpec, load_replay_profile, run_trial


def _trial(run, profile, **pert) -> dict:
    return run_trial(TrialSpec(plan_json=run.plan_json, seed=0, finger="floating", profile=profile, perturbation=Perturbation(**pert)))


def test_bilevel_plan_pivots_at_its_planned_mass(gear1_exec_run, profile):
    r = _trial(gear1_exec_run, profile)
    assert r["success"], r["events"]
    assert r["reason"] is None and r["time_of_failure"] is None
    assert r["theta_max_deg"] >= 90 - profile.judge.goal_tolerance_deg
    ff = r["finger_force"]
    # the calibration of docs/replay.md: RMS and peak error of the measured finger force
    assert ff["within_tolerance"], ff
    assert ff["rms_relative"] <= profile.judge.force_rms_tolerance
    assert ff["peak_error"] <= profile.judge.force_peak_tolerance
    assert r["true_params"]["mass"] == pytest.approx(0.14)


def test_withdrawn_finger_fails_with_finger_lost(gear1_run, profile):
    r = _trial(gear1_run, profile, withdraw_at_deg=0.0)
    assert not r["success"]
    assert r["reason"] == "finger_lost"
    assert r["time_of_failure"] < 0.1 and r["theta_max_deg"] < 1.0


def test_dropped_part_fails_with_dropped(gear1_exec_run, profile):
    r = _trial(gear1_exec_run, profile, withdraw_at_deg=40.0)
    assert not r["success"]
    assert r["reason"] == "dropped"
    kinds = [e["kind"] for e in r["events"]]
    assert kinds[:2] == ["finger_lost", "fell_back"]
    assert r["theta_max_deg"] == pytest.approx(40.0, abs=1.0)


def test_low_finger_friction_fails_with_finger_slipped(gear1_run, profile):
    r = _trial(gear1_run, profile, mu={"finger": 0.05})
    assert not r["success"]
    assert r["reason"] == "finger_slipped"
    assert r["true_params"]["mu_finger"] == pytest.approx(0.05)
    assert r["theta_max_deg"] < 2.0


def test_iiwa_pivots_the_executable_plan_and_tracks_its_force(gear1_exec_effort_run):
    """The calibration of the arm (docs/replay.md), at the planned mass, no noise, at the stiff level,
    on the execution-limited plan of least effort (`robustness.selection: effort`). The arm's
    constants were set on the plans of before the selection rule; of the canonical plans it pivots
    this one, not the default `margins` one (fell back at 30 N/m, the finger slipped at 60 N/m:
    docs/replay.md), nor the paper-faithful one (stalled at 0.4 deg at 30 N/m, slipped at 60 N/m).
    Calibrating the controller apart from the study is issue 26's."""
    stiff = load_replay_profile("stiff")
    r = run_trial(TrialSpec(plan_json=gear1_exec_effort_run.plan_json, seed=0, finger="iiwa", profile=stiff))
    assert r["success"], r["events"]
    assert r["finger_force"]["within_tolerance"], r["finger_force"]
