"""Issue 9 item 5: physical-check messages name the real cause, point at the line the user wrote
(or say the value is a default), never contradict their own numbers, and add no follow-on errors."""

from __future__ import annotations

import re

import pytest
from hardening_support import run_cli, spec_over

ERROR = re.compile(r"^error (?P<file>[^:]+):(?P<line>\d+):\d+: (?P<field>[\w.\[\]]+): (?P<message>.*)$")


def errors(tmp_path, body: str, base: str = "specs/gear1-benchmark.yaml") -> list[dict]:
    path = spec_over(tmp_path, "case", base, body)
    result = run_cli("validate", str(path))
    assert result.returncode == 2 and "Traceback" not in result.stderr
    found = [m.groupdict() for line in result.stderr.splitlines() if (m := ERROR.match(line))]
    assert found, result.stderr
    return found


def test_huge_mass_names_the_mass(tmp_path):
    (e,) = errors(tmp_path, "object: {mass: 1e20 kg}\n")
    assert e["file"].endswith("case.yaml") and e["line"] == "4" and e["field"] == "object.mass"
    assert "1000 kg" in e["message"] and "above B" not in e["message"]


@pytest.mark.parametrize("mass", ["1 g", "140 g", "900 kg"])
def test_equilibrium_does_not_depend_on_the_mass_scale(tmp_path, mass):
    """Statics is linear in the forces: a mass that is valid at one scale is valid at every scale."""
    path = spec_over(tmp_path, "scaled", "specs/gear1-benchmark.yaml", f"object: {{mass: {mass}}}\n")
    assert run_cli("validate", str(path)).returncode == 0


def test_frictionless_finger_names_the_friction_on_the_users_line(tmp_path):
    (e,) = errors(tmp_path, "contacts: {finger: {mu: 0}}\n")
    assert e["file"].endswith("case.yaml") and e["line"] == "4" and e["field"] == "contacts.finger.mu"
    assert "mu_P = 0" in e["message"] and "32.6 mm above B" in e["message"] and "spans 0 to 20 mm" in e["message"]
    assert "common.yaml" not in e["file"]


def test_wall_friction_is_blamed_when_the_user_wrote_it(tmp_path):
    (e,) = errors(tmp_path, "contacts: {wall: {mu: 2}}\n")
    assert e["field"] == "contacts.wall.mu" and e["line"] == "4" and "mu_A = 2" in e["message"]


def test_default_finger_position_says_it_is_a_default(tmp_path):
    """mu_P = 0.5 needs the finger 11.6 mm above B: the default p_y (w_F/4 = 5 mm) fails, the face's top would not."""
    (e,) = errors(tmp_path, "contacts: {finger: {mu: 0.5}}\n")
    assert e["file"].endswith("case.yaml") and e["field"] == "task.start.p_y"
    assert "task.start.p_y is not set in the spec, so its default applies" in e["message"]
    assert "at least 11.6 mm above B" in e["message"] and "5 mm above B" in e["message"]


def test_goal_below_start_is_one_error(tmp_path):
    (e,) = errors(tmp_path, "task: {start: {theta: 60 deg}, goal: {theta: 30 deg}}\n")
    assert e["field"] == "task.goal.theta" and "omega_max" not in e["message"]
