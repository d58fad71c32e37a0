"""Issue 9 item 4: the homotopy never loses a good plan. Gear 1 from 100 g to 300 g in 10 g steps,
benchmark and bilevel-mass: every plan is `optimal` and independently certified.

The 42 solves run in two worker processes (check_support.solve_all). Each plan's LPs are re-solved
with Clarabel only (with the closed forms and every residual check): the full three-solver
certificate takes about 4x longer per plan (gear-1 bilevel-mass: 8.3 s against 2.1 s), and the
three solvers' agreement is what tests/check/test_shipped.py checks on the shipped plans.
"""

from __future__ import annotations

import json

import pytest
from check_support import ROOT, solve_all

from pivotspec.check import Certificate
from pivotspec.model import Plan
from pivotspec.solve import load_profile

MASSES_G = range(100, 301, 10)
BASES = ("gear1-benchmark", "gear1-bilevel-mass")


def _spec(folder, base: str, mass_g: int):
    path = folder / f"{base}-{mass_g}g.yaml"
    path.write_text(
        f"pivotspec: 1\nextends: {ROOT / 'specs' / base}.yaml\nname: {base}-{mass_g}g\nobject: {{mass: {mass_g} g}}\n"
    )
    return path


@pytest.fixture(scope="module")
def sweep(tmp_path_factory, profile):
    folder = tmp_path_factory.mktemp("mass-sweep")
    paths = [_spec(folder, base, m) for base in BASES for m in MASSES_G]
    done = solve_all(paths, profile, solvers=("CLARABEL",))
    return {name: (Plan.model_validate_json(p), Certificate.model_validate_json(c)) for name, (p, c) in done.items()}


def test_mass_sweep_every_plan_certified(sweep):
    assert len(sweep) == len(BASES) * len(MASSES_G)
    bad = {
        name: (plan.status, plan.message, cert.verdict, cert.failures)
        for name, (plan, cert) in sweep.items()
        if plan.status != "optimal" or cert.verdict != "certified"
    }
    assert not bad, json.dumps(bad, indent=1)


def test_200_g_keeps_the_last_certified_stage(sweep):
    """The issue's case, where the eps = 1e-10 stage once failed (Restoration_Failed): the plan is
    certified, with a real margin (about 0.63 N); if a stage failed, the plan is the point of the
    last certified stage, marked by its final relaxation and named in the message."""
    plan, cert = sweep["gear1-bilevel-mass-200g"]
    assert plan.status == "optimal" and cert.verdict == "certified"
    bilevel = plan.solver["stages"][-1]
    eps_end = load_profile(bilevel["profile"]).schedule.eps_end
    assert bilevel["final_relaxation"] is not None
    kept = "kept the certified point of the stage at eps=" in plan.message
    assert kept == (bilevel["final_relaxation"] > eps_end), plan.message
    assert plan.margins.worst["eps_plus"].value > 0.5
