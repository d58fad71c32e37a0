"""Executable plans (issue 14): the execution limits hold in the solved plans, each can be
switched off, and the certificate's executability section flags a plan that violates one."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pivotspec.api import solve_spec
from pivotspec.check import certify_plan
from pivotspec.compile import compile_problem
from pivotspec.model import problem_from_spec
from pivotspec.spec import load_spec

ROOT = Path(__file__).resolve().parents[2]
EXEC = sorted(p.stem for p in (ROOT / "specs" / "exec").glob("*-*.yaml"))
LIMITS = {
    "finger_margin": 0.25,
    "edge_distance": 0.003,
    "slide_rate_max": 0.02,
    "force_rate_max": 10.0,
    "omega_rate_max": 2.0,
}


@pytest.fixture(scope="module")
def solved():
    """Every execution-ready shipped spec, solved and certified once: spec -> (plan, certificate)."""
    out = {}
    for stem in EXEC:
        plan = solve_spec(load_spec(ROOT / "specs" / "exec" / f"{stem}.yaml")).plan
        out[stem] = (plan, certify_plan(plan))
    return out


def test_the_shipped_execution_limits_are_the_documented_ones():
    spec = load_spec(ROOT / "specs/exec/gear1-bilevel-mass.yaml")
    assert spec.task.execution.model_dump() == pytest.approx(LIMITS)
    study = [f"{o}-{k}" for o in ("gear1", "peg1") for k in ("benchmark", "bilevel-com", "bilevel-mass")]
    calibration = [
        f"{o}-{k}" for o in ("gear2", "peg2") for k in ("benchmark", "bilevel-mass")
    ]  # benchmarks/calibrate_replay.py
    assert EXEC == sorted(study + calibration)


@pytest.mark.parametrize("stem", EXEC)
def test_execution_ready_specs_solve_and_are_certified_executable(solved, stem):
    plan, cert = solved[stem]
    assert plan.status == "optimal" and cert.verdict == "certified", cert.failures
    verdicts = {c.name: c.verdict for c in cert.executability}
    assert verdicts and set(verdicts.values()) == {"pass"}, verdicts


@pytest.mark.parametrize("stem", EXEC)
def test_each_limit_holds_in_the_solved_plan(solved, stem):
    plan, _ = solved[stem]
    prob = problem_from_spec(load_spec(ROOT / "specs" / "exec" / f"{stem}.yaml"))
    kn, iv, dt, tol = plan.knots, plan.intervals, prob.dt, 1e-7
    f_nP, f_tP, p_y = np.array(kn.f_nP), np.array(kn.f_tP), np.array(kn.p_y)
    assert np.all(np.abs(f_tP) <= (1 - prob.finger_margin) * prob.mu_P * f_nP + tol)  # E1
    assert min(p_y.min(), (prob.geom.w_F - p_y).min()) >= prob.edge_distance - tol  # E2
    assert max(max(iv.p_dot_plus), max(iv.p_dot_minus)) <= prob.slide_rate_max + tol  # E3
    assert np.abs(np.diff(f_nP)).max() <= dt * prob.force_rate_max + tol  # E4
    assert np.abs(np.diff(f_tP)).max() <= dt * prob.force_rate_max + tol
    assert np.abs(np.diff(iv.omega)).max() <= dt * prob.omega_rate_max + tol  # E5
    assert min(v for v in plan.margins.finger_margin if v is not None) >= prob.finger_margin - tol  # E6, reported


def _compiled(tmp_path, off: str):
    """The compiled gear-1 execution-ready bilevel model with the limit `off` switched off."""
    spec = tmp_path / "s.yaml"
    spec.write_text(f"pivotspec: 1\nextends: {(ROOT / 'specs/exec/gear1-bilevel-mass.yaml').as_posix()}\n"
                    f"task: {{execution: {{{off}: null}}}}\n")  # fmt: skip
    prob = problem_from_spec(load_spec(spec))
    return prob, compile_problem(prob).model


@pytest.mark.parametrize("off", list(LIMITS))
def test_each_limit_can_be_switched_off(tmp_path, off):
    prob, m = _compiled(tmp_path, off)
    assert getattr(prob, off) is None
    on = {name: getattr(prob, name) is not None for name in LIMITS}
    assert on == {name: name != off for name in LIMITS}
    assert (m.component("force_rate") is not None) == on["force_rate_max"]
    assert (m.component("omega_rate") is not None) == on["omega_rate_max"]
    assert m.p_y[5].bounds == ((0.003, 0.017) if on["edge_distance"] else (0.0, 0.020))
    assert m.p_dot_plus[5].bounds[1] == (0.02 if on["slide_rate_max"] else None)
    assert prob.mu_P_plan == (0.75 * 0.8 if on["finger_margin"] else 0.8)


def _failed(cert) -> dict[str, int | None]:
    return {c.name: c.knot for c in cert.checks + cert.executability if c.verdict == "fail"}


TAMPER = {  # name of the executability check -> how a hand edit violates its limit at index k
    "execution.finger_cone_usage": lambda p, k: p.knots.f_tP.__setitem__(k, 0.8 * p.knots.f_nP[k]),
    "execution.edge_distance": lambda p, k: p.knots.p_y.__setitem__(k, 0.001),
    "execution.slide_rate": lambda p, k: p.intervals.p_dot_plus.__setitem__(k, 0.05),
    # every knot after k raised: only interval k's rate changes (a single knot would change two)
    "execution.force_rate": lambda p, k: p.knots.f_nP.__setitem__(
        slice(k + 1, None), [f + 5.0 for f in p.knots.f_nP[k + 1 :]]
    ),
    "execution.omega_rate": lambda p, k: p.intervals.omega.__setitem__(k, p.intervals.omega[k - 1] + 0.5),
}
RESIDUAL = {  # the table row of eq. (13) that the same edit violates (None: a bound or no row)
    "execution.finger_cone_usage": None,  # the planned cone (0.75 mu_P) only binds where the finger slides
    "execution.edge_distance": "bounds.p_y",
    "execution.slide_rate": "bounds.p_dot_plus",
    "execution.force_rate": "limits.force_rate_f_nP",
    "execution.omega_rate": "limits.omega_rate",
}


@pytest.mark.parametrize("check", list(TAMPER))
def test_the_certificate_flags_a_hand_edited_violation_at_its_knot(solved, check):
    plan = solved["peg1-bilevel-mass"][0].model_copy(deep=True)
    k = 6
    TAMPER[check](plan, k)
    failed = _failed(certify_plan(plan))
    # the omega edit changes the rate both into and out of interval k: the larger change is named
    assert failed.get(check) in ((k - 1, k) if check == "execution.omega_rate" else (k,)), failed
    if RESIDUAL[check]:
        assert RESIDUAL[check] in failed, failed


def test_paper_faithful_plans_are_warned_not_failed(tmp_path):
    plan = solve_spec(load_spec(ROOT / "specs/peg2-benchmark.yaml")).plan
    cert = certify_plan(plan)
    assert cert.verdict == "certified"
    usage = next(c for c in cert.executability if c.name == "execution.finger_cone_usage")
    assert usage.verdict == "warn" and usage.value == pytest.approx(1.0, abs=1e-6)  # the benchmark runs at the cone
    assert any(line.startswith("execution.finger_cone_usage") for line in cert.warnings)
