"""The finger registry: a finger defined here, outside the package, is registered and replayed with
no file of the package touched; its profile section is validated by its own model; unknown names
are refused, with the registered ones listed, by the trial, the profile and the CLI (exit 2)."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from pivotspec.cli import app
from pivotspec.replay import TrialSpec, load_replay_profile, run_trial
from pivotspec.replay.fingers import FingerSection, finger, fingers, register, unregister
from pivotspec.replay.fingers.floating import FloatingFinger, FloatingSection
from pivotspec.replay.profiles import ReplayProfile
from pivotspec.spec import SpecError


class ToySection(FloatingSection):
    """The toy's section: a floating tip whose spring defaults to the shipped floating finger's 15 N/m."""

    stiffness: float = 15.0
    colour: str = "red"  # a field of its own, which no shipped finger has


class ToyTip(FloatingFinger):
    """A floating tip with a section of its own (defined in a test: the package knows nothing of it)."""

    name = "toy"
    summary = "a test's floating tip"
    Section = ToySection


@pytest.fixture
def toy():
    register(ToyTip)
    yield ToyTip
    unregister("toy")


def test_a_finger_defined_outside_the_package_replays_a_plan(toy, calibration_run, profile):
    """The toy is the floating finger with its own section (the shipped profile has none: its
    defaults, 15 N/m, are the default profile's floating stiffness): it pivots the calibration plan
    as planned, trial for trial as the floating finger does."""
    assert fingers()[-1] == "toy" and finger("toy") is ToyTip
    assert profile.section("toy") == ToySection()
    got = run_trial(TrialSpec(plan_json=calibration_run.plan_json, seed=0, finger="toy", profile=profile))
    ref = run_trial(TrialSpec(plan_json=calibration_run.plan_json, seed=0, finger="floating", profile=profile))
    assert got["finger"] == "toy" and got["pivoted"] and got["as_planned"], got["events"]
    same = ("pivoted", "as_planned", "theta_max_deg", "time_to_goal", "finger_force", "drive", "p_y")
    assert {k: got[k] for k in same} == {k: ref[k] for k in same}
    # another stiffness in the toy's section changes the replay: the controller reads the toy's own section
    stiff = ReplayProfile.model_validate(profile.model_dump() | {"toy": {"stiffness": 60.0}})
    again = run_trial(TrialSpec(plan_json=calibration_run.plan_json, seed=0, finger="toy", profile=stiff))
    assert again["drive"]["rms"] != got["drive"]["rms"]


def test_a_profile_section_is_validated_by_its_fingers_model(toy, tmp_path):
    path = tmp_path / "toy.yaml"
    path.write_text("toy: {colour: blue, stiffness: 40}\niiwa: {stiffness_along: 90}\n")
    prof = load_replay_profile(path)
    section = prof.section("toy")
    assert isinstance(section, ToySection) and section.colour == "blue" and section.stiffness == 40.0
    assert prof.section("iiwa").model_dump()["stiffness_along"] == 90.0
    path.write_text("toy: {colour: blue, stiffnes: 40}\niiwa: {stiffness_along: -1}\n")
    with pytest.raises(SpecError) as exc:
        load_replay_profile(path)
    text = str(exc.value)
    assert "toy.yaml:1:21: toy.stiffnes: unknown field" in text, text
    assert "toy.yaml:2:8: iiwa.stiffness_along: expected a value greater than or equal to 0" in text, text


def test_an_unknown_finger_is_refused_with_the_registered_ones(calibration_run):
    listed = ", ".join(fingers())
    with pytest.raises(ValueError, match=f"unknown finger 'hand'; registered: {listed}$"):
        finger("hand")
    with pytest.raises(ValueError, match="unknown finger 'hand'"):  # not the iiwa, as before the registry
        run_trial(TrialSpec(plan_json=calibration_run.plan_json, seed=0, finger="hand", profile=load_replay_profile()))
    with pytest.raises(
        Exception, match=f"unknown field 'hand'; expected a setting .* or a registered finger \\({listed}\\)"
    ):
        ReplayProfile.model_validate({"hand": {"stiffness": 1.0}})


def test_the_finger_sections_are_finger_sections():
    for name in fingers():
        assert issubclass(finger(name).Section, FingerSection)
        assert isinstance(load_replay_profile().section(name), finger(name).Section)


@pytest.mark.parametrize(
    "args, option",
    [
        (("replay", "{run}", "--finger", "hand"), "--finger"),
        (("study", "mass-mismatch", "--fingers", "floating,hand"), "--fingers"),
    ],
)
def test_the_cli_refuses_an_unknown_finger_with_the_list(args, option, calibration_dir):
    res = CliRunner().invoke(app, [a.format(run=calibration_dir) for a in args])
    assert res.exit_code == 2, res.output
    lines = [line for line in res.output.splitlines() if line.strip()]
    assert len(lines) == 1 and option in lines[0] and ", ".join(fingers()) in lines[0], res.output


@pytest.mark.parametrize("command", [("replay",), ("study", "mass-mismatch")])
def test_the_cli_help_lists_the_registered_fingers(toy, command):
    res = CliRunner().invoke(app, [*command, "--help"], env={"COLUMNS": "400"}, terminal_width=400)
    assert res.exit_code == 0
    for name in fingers():
        assert f"{name} ({finger(name).summary})" in res.output, res.output
