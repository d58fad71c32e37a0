"""The `starts:` field of solver profiles and the start variants of the quasi-static sweep (no solves)."""

from __future__ import annotations

from pathlib import Path
from typing import get_args

import numpy as np
import pytest
from pydantic import ValidationError

from pivotspec.compile.initial import SCHEDULES, quasi_static_sweep
from pivotspec.model import problem_from_spec
from pivotspec.solve import load_profile
from pivotspec.solve.profiles import ScheduleName, Start
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]


def test_shipped_multistart_profile_parses_with_distinct_names():
    prof = load_profile("multistart")
    names = [s.name for s in prof.starts]
    assert names[0] == "benchmark" and len(names) == 8 and len(set(names)) == 8
    assert "sweep(p_y=0.75,smooth)" in names


def test_single_start_profiles_have_no_starts():
    for name in ("pivoting", "default", "direct", "translator"):
        assert load_profile(name).starts == []


@pytest.mark.parametrize(
    "starts, message",
    [
        (["benchmark", "benchmark"], "distinct"),
        ([{"kind": "benchmark", "p_y": 0.5}], "benchmark start takes no p_y"),
        ([{"p_y": 1.5}], "less than or equal to 1"),
        ([{"schedule": "zigzag"}], "linear"),
        (["random"], "benchmark"),
    ],
)
def test_bad_starts_are_clear_errors(starts, message):
    with pytest.raises(ValidationError, match=message):
        load_profile("pivoting", starts=starts)


def test_schedule_names_are_the_sweeps():
    assert set(get_args(ScheduleName)) == set(SCHEDULES)


@pytest.mark.parametrize("schedule", sorted(SCHEDULES))
def test_sweep_schedules_go_from_start_to_goal_within_omega_max(schedule):
    prob = problem_from_spec(load_spec(ROOT / "specs/gear1-bilevel-mass.yaml"))
    v = quasi_static_sweep(prob, schedule=schedule)
    assert v["theta"][0] == prob.theta_start and v["theta"][-1] == pytest.approx(prob.theta_goal, abs=1e-15)
    assert np.all(v["omega"] >= 0) and np.all(v["omega"] <= prob.omega_max + 1e-12)


def test_sweep_moves_the_finger_to_the_preferred_position():
    prob = problem_from_spec(load_spec(ROOT / "specs/gear1-bilevel-mass.yaml"))
    plain, moved = quasi_static_sweep(prob), quasi_static_sweep(prob, p_y=0.5)
    assert plain["p_y"][0] == moved["p_y"][0] == prob.p_y_start
    # where the middle of the face admits an equilibrium the finger is there
    assert np.mean(np.isclose(moved["p_y"][1:], 0.5 * prob.geom.w_F)) > 0.5
    assert not np.allclose(plain["p_y"], moved["p_y"])


def test_start_names():
    assert Start.model_validate("sweep").name == "sweep"
    assert Start(p_y=0.5).name == "sweep(p_y=0.5)"
    assert Start(schedule="early").name == "sweep(early)"


@pytest.mark.parametrize(
    "text, where",
    [
        ("starts: [benchmark, {p_y: 7}]\n", ":1:22: starts[1].p_y: expected a value less than or equal to 1 (got 7)"),
        (
            "schedule: {eps_start: 1e-1}\nextends: default\n",
            ":2:1: extends: unknown field 'extends'; expected one of: name,",
        ),
        ("starts: [benchmark, {p_y: \n", ":2:1: YAML syntax error"),
        # what IPOPT itself refuses: a misspelt name, a wrong type, a value outside its settings
        ("name: x\nipopt: {max_itr: 50}\n", ":2:1: ipopt: IPOPT refuses max_itr = 50: No such IPOPT option: max_itr"),
        ("ipopt: {max_iter: many}\n", ":1:1: ipopt: IPOPT refuses max_iter = 'many': type mismatch"),
        (
            "ipopt: {mu_strategy: fast, tol: 1.0e-8}\n",
            ":1:1: ipopt: IPOPT refuses mu_strategy = 'fast': Setting: \"fast\" is not a valid setting",
        ),
        # a schedule whose stage list would not end (eps_factor near 1), or an eps that is no number
        (
            "schedule: {eps_factor: 0.999999999999}\n",
            ":1:1: schedule: eps_factor 0.999999999999 takes 20723724280366 stages",
        ),
        ("name: x\nschedule:\n  eps_start: .inf\n", ":3:3: schedule.eps_start: expected a finite number (got inf)"),
    ],
)
def test_a_bad_profile_file_names_its_line_and_field(tmp_path, text, where):
    from typer.testing import CliRunner

    from pivotspec.cli import app

    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    result = CliRunner().invoke(
        app,
        [
            "compile-solve",
            str(ROOT / "specs/peg1-bilevel-mass.yaml"),
            "--profile",
            str(bad),
            "--no-check",
            "--out",
            str(tmp_path / "runs"),
        ],
        catch_exceptions=False,
    )
    flat = "".join(result.output.split())  # the console may fold a long line anywhere
    assert result.exit_code == 2 and "".join(f"{bad}{where}".split()) in flat and "Traceback" not in result.output


def test_stage_count_is_the_schedule_length_and_the_shipped_profiles_are_far_below_the_cap():
    from pivotspec.solve.profiles import MAX_STAGES, Schedule

    for factor, end in [(0.1, 1e-10), (0.5, 1e-10), (0.9, 1e-4), (0.3, 1e-1), (0.979, 1e-10)]:
        schedule = Schedule(eps_start=0.1, eps_factor=factor, eps_end=end)
        assert schedule.stage_count() == len(schedule.values()) <= MAX_STAGES
    for name in ("default", "multistart", "pivoting", "translator"):
        assert load_profile(name).schedule.stage_count() * 10 <= MAX_STAGES


def test_a_profile_file_of_ones_own_solves_and_is_checked_with_it(tmp_path):
    """A user's profile file, named as no shipped profile is, holds through the check too (the
    check used to look its tolerances up by name in solvers/ and stopped with a traceback)."""
    from typer.testing import CliRunner

    from pivotspec.cli import app

    mine = tmp_path / "mine.yaml"
    mine.write_text((ROOT / "pivotspec/solvers/pivoting.yaml").read_text().replace("name: pivoting", "name: mine"))
    assert load_profile(mine).name == "mine"
    result = CliRunner().invoke(
        app,
        [
            "compile-solve",
            str(ROOT / "specs/peg2-benchmark.yaml"),
            "--profile",
            str(mine),
            "--no-figures",
            "--out",
            str(tmp_path / "runs"),
        ],
        catch_exceptions=False,
    )
    assert result.exit_code == 0, result.output
    assert "check: certified" in result.output


@pytest.mark.parametrize(
    "name", ["a" * 300, "a" * 300 + ".yaml", "a\0b"], ids=["too-long", "too-long-yaml", "nul-byte"]
)
def test_a_profile_name_no_file_system_takes_is_a_clear_error(tmp_path, name):
    from typer.testing import CliRunner

    from pivotspec.cli import app

    result = CliRunner().invoke(
        app,
        [
            "compile-solve",
            str(ROOT / "specs/peg1-bilevel-mass.yaml"),
            "--profile",
            name,
            "--no-check",
            "--out",
            str(tmp_path / "runs"),
        ],
    )
    assert result.exit_code == 2, result.output
    assert "error solver profile:" in result.output and "Traceback" not in result.output
    flat = "".join(result.output.split())
    assert "nosolverprofile" in flat or "Filenametoolong" in flat
