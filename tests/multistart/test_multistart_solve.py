"""Multi-start (pivotspec.pipeline.multistart): deterministic, never worse than its first start, every
start recorded with its status. Real solves of peg 2 robust to mass with the implicit pairing,
where starts have reached different local optima (about 1 s per start)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pivotspec.api import solve_spec
from pivotspec.model import Plan
from pivotspec.pipeline.multistart import IMPROVEMENT, score
from pivotspec.solve import load_profile
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]
SPEC = ROOT / "specs" / "peg2-bilevel-mass.yaml"
# measured on an earlier machine (docs/multistart.md) the first start reached eps+* 0.386 N and the
# benchmark start 0.418 N; on others all three reach 0.418 N: which local optimum a start finds
# depends on the machine's floating point, so the tests below hold in either case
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
def alone(spec):
    """Each start solved on its own (a single-start solve from it)."""
    return [solve_spec(spec, "pivoting", start=start).plan for start in _profile().starts]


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


def test_never_worse_than_any_start_and_noise_never_decides(sequential, alone):
    assert all(plan.status == "optimal" for plan in alone)
    # the record of each start is that start's own solve, number for number
    assert [s.margins for s in sequential.starts] == [{k: w.value for k, w in p.margins.worst.items()} for p in alone]
    scores = [score(p) for p in alone]
    assert score(sequential) >= max(scores) / (1 + IMPROVEMENT)
    if max(scores) > scores[0] * (1 + IMPROVEMENT):
        # a weaker first start is beaten
        assert score(sequential) > scores[0] * (1 + IMPROVEMENT) and not sequential.starts[0].kept
    else:
        # starts at the same optimum differ by solver noise only: the first is kept
        assert sequential.starts[0].kept


def test_deterministic_in_processes_and_in_process(sequential, parallel):
    """Same spec, same starts: the same best plan, margins byte for byte, whether the starts ran in
    two processes or one after the other in this one."""
    assert parallel.margins.model_dump_json() == sequential.margins.model_dump_json()
    assert parallel.knots.model_dump_json() == sequential.knots.model_dump_json()
    assert [(s.start, s.status, s.score, s.kept) for s in parallel.starts] == [
        (s.start, s.status, s.score, s.kept) for s in sequential.starts
    ]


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
