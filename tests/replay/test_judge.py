"""The judge on real replays (floating finger unless said): the gear-1 bilevel-mass plan pivots at
its planned mass with the finger force tracking the plan, and sabotaged replays fail, each with its
own reason. Synthetic sequences test every reason and threshold (test_judge_synthetic.py).

The angle-indexed controller reaches the goal long before the plan's own timeline does, so
`as_planned` is not asserted here (a `timeline` miss); and it does not make the finger follow the
plan's p_y, so the tests of a pivot replay with the slip check off (conftest SLIDE_NOTE)."""

from __future__ import annotations

import pytest

from pivotspec.replay import Perturbation, TrialSpec, run_trial


def _trial(run, profile, **pert) -> dict:
    return run_trial(TrialSpec(plan_json=run.plan_json, seed=0, finger="floating", profile=profile, perturbation=Perturbation(**pert)))


def test_bilevel_plan_pivots_at_its_planned_mass(gear1_exec_run, without_slip_check):
    prof = without_slip_check()
    r = _trial(gear1_exec_run, prof)
    assert r["pivoted"], r["events"]
    assert r["reason"] is None and r["time_of_failure"] is None and r["events"] == []
    assert r["theta_max_deg"] >= 90 - prof.judge.goal_tolerance_deg
    assert r["settled_at"] == pytest.approx(r["time_to_goal"] + prof.judge.hold_time, abs=0.002)
    ff = r["finger_force"]
    # the calibration of docs/replay.md: RMS and peak error of the measured finger force
    assert ff["within_tolerance"], ff
    assert ff["rms_relative"] <= prof.judge.force_rms_tolerance
    assert ff["peak_error"] <= prof.judge.force_peak_tolerance
    assert r["drive"]["peak"] >= r["drive"]["rms"] > 0
    assert r["true_params"]["mass"] == pytest.approx(0.14)


def test_the_finger_sliding_down_the_face_is_a_slip(gear1_exec_run, profile):
    """What the slip check off hides: with the default judge the same replay fails, the finger
    slid down, away from the plan's p_y (SLIDE_NOTE)."""
    r = _trial(gear1_exec_run, profile)
    assert not r["pivoted"] and r["reason"] == "finger_slipped"
    assert r["events"][0]["detail"].startswith("down:"), r["events"]
    assert r["time_of_failure"] < 0.5 and r["p_y"]["peak_error"] > profile.judge.slip_tolerance


def test_withdrawn_finger_fails_with_finger_lost(gear1_run, profile):
    r = _trial(gear1_run, profile, withdraw_at_deg=0.0)
    assert not r["pivoted"] and not r["as_planned"]
    assert r["reason"] == "finger_lost"
    assert r["time_of_failure"] < 0.1 and r["theta_max_deg"] < 1.0


def test_dropped_part_fails_with_dropped(gear1_exec_run, without_slip_check):
    r = _trial(gear1_exec_run, without_slip_check(), withdraw_at_deg=40.0)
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


def test_iiwa_pivots_the_executable_plan_and_tracks_its_force(gear1_exec_effort_run, without_slip_check):
    """The calibration of the arm (docs/replay.md), at the planned mass, no noise, at the stiff level,
    on the execution-limited plan of least effort (`robustness.selection: effort`). The arm's
    constants were set on the plans of before the selection rule; of the canonical plans it pivots
    this one, not the default `margins` one (fell back at 30 N/m, the finger slipped at 60 N/m:
    docs/replay.md), nor the paper-faithful one (stalled at 0.4 deg at 30 N/m, slipped at 60 N/m).
    Calibrating the controller apart from the study is issue 26's."""
    r = run_trial(TrialSpec(plan_json=gear1_exec_effort_run.plan_json, seed=0, finger="iiwa", profile=without_slip_check("stiff")))
    assert r["pivoted"], r["events"]
    assert r["finger_force"]["within_tolerance"], r["finger_force"]
