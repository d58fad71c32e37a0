"""Multi-start (pivotspec.solve.multistart): deterministic, never worse than its first start, every
start recorded with its status. Real solves of peg 2 robust to mass with the implicit pairing,
where the starts reach different local optima (about 1 s per start)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pivotspec.api import solve_spec
from pivotspec.model import Plan
from pivotspec.solve import load_profile
from pivotspec.solve.multistart import IMPROVEMENT, score
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]
SPEC = ROOT / "specs" / "peg2-bilevel-mass.yaml"
# a weak first start: with the implicit pairing (docs/multistart.md) it reaches eps+* 0.386 N against
# the benchmark start's 0.418 N, so best-of and first-start differ measurably
STARTS = [{"p_y": 0.75, "schedule": "smooth"}, "benchmark", {"schedule": "late"}]


def _profile(**fields):
    return load_profile("pivoting", starts=STARTS, **fields)


@pytest.fixture(scope="module")
def spec():
    spec = load_spec(SPEC)
    return spec.model_copy(update={"task": spec.task.model_copy(update={"finger_pairing": "implicit"})})


@pytest.fixture(scope="module")
def sequential(spec):
    return solve_spec(spec, _profile(start_workers=1)).plan


@pytest.fixture(scope="module")
def parallel(spec):
    return solve_spec(spec, _profile(start_workers=2)).plan


@pytest.fixture(scope="module")
def first_alone(spec):
    """The first start solved on its own (a single-start solve from it)."""
    return solve_spec(spec, "pivoting", start=_profile().starts[0]).plan


def test_every_start_is_recorded_in_order(sequential):
    assert [s.start for s in sequential.starts] == ["sweep(p_y=0.75,smooth)", "benchmark", "sweep(late)"]
    assert sum(s.kept for s in sequential.starts) == 1
    for s in sequential.starts:
        assert s.status == "optimal" and s.iterations > 0 and s.time > 0
        assert set(s.margins) >= {"eps_plus", "eps_minus", "r_plus", "r_minus"}


def test_kept_plan_is_the_best_certified_start(sequential):
    kept = next(s for s in sequential.starts if s.kept)
    # no certified start beats the kept one by more than the noise margin (multistart.IMPROVEMENT)
    assert all(s.score <= kept.score * (1 + IMPROVEMENT) for s in sequential.starts if s.score is not None)
    assert sequential.margins.worst["eps_plus"].value == kept.margins["eps_plus"]
    assert score(sequential) == kept.score


def test_never_worse_than_its_first_start(sequential, first_alone):
    assert first_alone.status == "optimal"
    assert score(sequential) >= score(first_alone)
    # the record of the first start is that start's own solve, number for number
    assert sequential.starts[0].margins == {k: w.value for k, w in first_alone.margins.worst.items()}
    # and here the weak first start is beaten (otherwise this test could not tell best-of from first)
    assert score(sequential) > score(first_alone) * (1 + 1e-3)


def test_deterministic_in_processes_and_in_process(sequential, parallel):
    """Same spec, same starts: the same best plan, margins byte for byte, whether the starts ran in
    two processes or one after the other in this one."""
    assert parallel.margins.model_dump_json() == sequential.margins.model_dump_json()
    assert parallel.knots.model_dump_json() == sequential.knots.model_dump_json()
    assert [(s.start, s.status, s.score, s.kept) for s in parallel.starts] == [(s.start, s.status, s.score, s.kept) for s in sequential.starts]


def test_plan_json_round_trip_keeps_the_starts(sequential):
    again = Plan.model_validate_json(sequential.model_dump_json())
    assert again.starts == sequential.starts


def test_a_plan_without_starts_still_loads(sequential):
    old = json.loads(sequential.model_dump_json())
    del old["starts"]  # a plan.json written before multi-start existed
    assert Plan.model_validate(old).starts is None


def test_failed_starts_are_recorded_with_their_status(spec):
    """Five IPOPT iterations per stage certify no start: each is recorded failed with its solve's own
    status and message, and the plan is the first start's, with its failed status."""
    plan = solve_spec(spec, _profile(start_workers=1, ipopt={"max_iter": 5})).plan
    assert [s.status for s in plan.starts] == ["failed"] * 3
    assert all(s.score is None and "IPOPT" in s.message for s in plan.starts)
    assert plan.status == "failed" and plan.starts[0].kept
