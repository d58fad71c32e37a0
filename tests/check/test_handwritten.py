"""A plan written by hand (not by the solver) in the plan.json format is checked the same way."""

from __future__ import annotations

import json

import numpy as np
import pytest
from check_support import ROOT

from pivotspec.check import certify_plan, load_plan
from pivotspec.compile.initial import quasi_static_sweep
from pivotspec.model import Intervals, Plan, closed_form_margins, knots_from_arrays, problem_from_spec
from pivotspec.spec import load_spec


def sweep_plan(spec_name: str) -> Plan:
    """docs/plan-format.md's recipe: a quasi-static sweep turned into a Plan."""
    spec = load_spec(ROOT / "specs" / f"{spec_name}.yaml")
    prob = problem_from_spec(spec)
    v = quasi_static_sweep(prob)
    knots = knots_from_arrays(prob, v)
    return Plan(
        status="optimal",
        spec=spec.model_dump(mode="json"),
        knots=knots,
        intervals=Intervals(
            omega=v["omega"].tolist(), p_dot_plus=v["p_dot_plus"].tolist(), p_dot_minus=v["p_dot_minus"].tolist()
        ),
        margins=closed_form_margins(prob, knots),
        solver={"profile": "default"},
    )


@pytest.mark.parametrize("spec_name", ["peg2-benchmark", "peg1-bilevel-com"])
def test_quasi_static_sweep_written_by_hand_is_certified(tmp_path, spec_name):
    plan = sweep_plan(spec_name)
    (tmp_path / "plan.json").write_text(plan.model_dump_json(indent=1))
    read, _ = load_plan(tmp_path)
    cert = certify_plan(read)
    assert cert.verdict == "certified", cert.failures
    assert not any(c.name.startswith("mpec.") for c in cert.checks)  # no MPEC values to compare
    if "bilevel" in spec_name:  # a hand-written plan is certified, and said to be no canonical plan (docs/selection.md)
        assert cert.check("selection.solved").verdict == "warn"


def test_minimal_literal_plan_with_spec_defaults_left_out(tmp_path):
    """Only the fields a person must write: a short spec (defaults filled on load) and the arrays."""
    full = sweep_plan("peg2-benchmark")
    spec = {
        "pivotspec": 1,
        "name": "hand-peg2",
        "object": {
            "shape": "peg",
            "mass": 0.085,
            "rectangles": [{"length": 0.04, "width": 0.011}, {"length": 0.028, "width": 0.01}],
        },
        "task": {"horizon": 15, "dt": 0.1, "goal": {"theta": np.pi / 2}},
    }
    doc = {
        "status": "optimal",
        "spec": spec,
        "knots": full.knots.model_dump(),
        "intervals": full.intervals.model_dump(),
        "margins": full.margins.model_dump(),
    }
    path = tmp_path / "hand.json"
    path.write_text(json.dumps(doc))
    plan, _ = load_plan(path)
    cert = certify_plan(plan)
    assert cert.verdict == "certified", cert.failures
    assert cert.profile == "default"  # no solver record: the default profile's tolerances


def test_hand_written_finger_slip_without_a_saturated_cone_fails_complementarity():
    plan = sweep_plan("peg2-benchmark")
    k = 5  # the finger slides both ways during interval k (no net motion), forces inside the cone
    plan.intervals.p_dot_plus[k] = plan.intervals.p_dot_minus[k] = 1e-3
    bad = {c.name: c.knot for c in certify_plan(plan).checks if c.verdict == "fail"}
    assert bad == {"finger.complementarity_plus": k, "finger.complementarity_minus": k}
