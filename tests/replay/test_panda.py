"""The Franka Emika Panda (pivotspec/replay/fingers/panda.py) on a real replay: it pivots the
calibration plan at its planned mass with the finger force tracked within the judge's tolerance,
and the issue's gear-1 execution-limited plan under MPC, and every joint keeps the margin from its
limits that docs/replay.md states, through the pivot."""

from __future__ import annotations

import numpy as np

from pivotspec import mechanics
from pivotspec.replay import MpcSettings, TrialSpec, run_trial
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
    """The issue's plan at its planned mass, open loop: the Panda reaches the floating finger's
    verdict (today both `finger_slipped` near 22-25 deg, where the plan slides the finger up the face
    and the reference controller's finger sticks, docs/replay.md "Fingers"), with the finger force
    tracked within the judge's tolerance and its joints off their limits: what the arm adds is not
    the failure."""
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


def test_under_mpc_the_panda_pivots_the_gear1_execution_plan_and_tracks_every_plan_it_follows(gear1_exec_run, profile):
    """The issue's check closed loop (docs/replay.md, "The gear-1 execution-limited plan"): the
    Panda pivots the plan at its planned mass, its joints off their limits. The force follows each
    re-plan within the judge's peak tolerance except right after a re-plan steps the planned force
    by more than that tolerance (the judge compares with the plan being followed, so a step is an
    error for any finger: the floating finger's peak is 7.3 N there too); the RMS is within it."""
    r = run_trial(
        TrialSpec(
            plan_json=gear1_exec_run.plan_json,
            seed=0,
            finger="panda",
            profile=profile,
            control=MpcSettings(latency="0"),
            series=True,
        )
    )
    assert r["pivoted"], (r["reason"], r["events"])
    assert r["true_params"]["mass"] == gear1_exec_run.plan.spec["object"]["mass"]
    tol = profile.judge.force_peak_tolerance
    assert r["finger_force"]["rms_relative"] <= profile.judge.force_rms_tolerance, r["finger_force"]
    cols = r["series"]["columns"]
    planned = np.array(
        [
            mechanics.finger_force(th, fn, ft)
            for th, fn, ft in zip(cols["theta"], cols["planned_f_nP"], cols["planned_f_tP"])
        ]
    )
    measured = np.column_stack([cols["measured_finger_x"], cols["measured_finger_y"]])
    touched = np.flatnonzero(np.linalg.norm(measured, axis=1) > 0)[0]  # the judge's window opens at the first contact
    error = np.linalg.norm(measured - planned, axis=1)[touched:]
    jump = np.r_[0.0, np.linalg.norm(np.diff(planned, axis=0), axis=1)][touched:]
    settle = round(0.1 * r["series"]["hz"])  # samples in which the 50 Hz filtered force follows a step
    after_step = np.convolve(jump > tol, np.ones(settle + 1), mode="full")[: len(jump)] > 0
    assert np.all(after_step[error > tol]), np.flatnonzero(error > tol)
    assert min(r["joint_margins"].values()) >= MARGIN, r["joint_margins"]
