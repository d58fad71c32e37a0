"""The Franka Emika Panda (pivotspec/replay/fingers/panda.py) on a real replay: it pivots the
calibration plan at its planned mass with the finger force tracked within the judge's tolerance,
and every joint keeps the margin from its limits that docs/replay.md states, through the pivot."""

from __future__ import annotations

import numpy as np

from pivotspec.replay import TrialSpec, run_trial
from pivotspec.replay.fingers import finger

MARGIN = 1.0  # rad: the smallest margin of any joint over the pivot that docs/replay.md documents


def test_the_panda_pivots_with_the_force_tracked_and_its_joints_off_their_limits(calibration_run, profile):
    r = run_trial(TrialSpec(plan_json=calibration_run.plan_json, seed=0, finger="panda", profile=profile))
    assert r["pivoted"], (r["events"], r["misses"])
    assert r["theta_max_deg"] >= 90 - profile.judge.goal_tolerance_deg
    assert r["true_params"]["mass"] == calibration_run.plan.spec["object"]["mass"]  # the planned mass
    ff = r["finger_force"]
    assert ff["within_tolerance"], ff
    assert (
        ff["rms_relative"] <= profile.judge.force_rms_tolerance
        and ff["peak_error"] <= profile.judge.force_peak_tolerance
    )
    margins = r["joint_margins"]
    assert sorted(margins) == [f"panda_joint{i}" for i in range(1, 8)]
    assert min(margins.values()) >= MARGIN, margins


def test_the_panda_urdf_has_a_fingertip_and_no_gripper():
    """The gripper goes, the placeholder inertias are replaced, the fingertip is the last link."""
    text = finger("panda").fingertip_urdf(0.001)
    assert "finger_joint" not in text and "grasptarget" not in text and "<visual>" not in text
    assert 'ixx="0.1"' not in text
    assert text.rstrip().endswith("</robot>") and text.count('<sphere radius="0.001"/>') == 1
    assert np.isclose(finger("panda").stick, 0.105)


def test_on_the_gear1_execution_plan_the_panda_does_what_the_floating_finger_does(gear1_exec_run, profile):
    """The issue's plan at its planned mass: the Panda reaches the floating finger's verdict (today
    both `finger_slipped` near 10 deg, where the plan slides the finger up the face and the
    reference controller's finger sticks, docs/replay.md "Fingers"), with the finger force tracked
    within the judge's tolerance and its joints off their limits: what the arm adds is not the failure."""
    got = {
        f: run_trial(TrialSpec(plan_json=gear1_exec_run.plan_json, seed=0, finger=f, profile=profile))
        for f in ("panda", "floating")
    }
    assert got["panda"]["true_params"]["mass"] == gear1_exec_run.plan.spec["object"]["mass"]
    assert (got["panda"]["pivoted"], got["panda"]["reason"]) == (
        got["floating"]["pivoted"],
        got["floating"]["reason"],
    ), got["panda"]["events"]
    for r in got.values():
        assert r["finger_force"]["within_tolerance"], r["finger_force"]
    assert min(got["panda"]["joint_margins"].values()) >= MARGIN
