"""The registry of uncertainty sets (issues 8 and 28): a kind registered from outside the package
is compiled, solved, checked and printed, and its spec check reported, with no other file touched;
the stages read the kinds from the registry alone (no adapter, no table of kinds of their own)."""

from __future__ import annotations

import dataclasses
import json
import math
import pickle
from pathlib import Path

import numpy as np
import pydantic
import pytest
from typer.testing import CliRunner

from pivotspec import mechanics
from pivotspec.check import margin_tolerance
from pivotspec.cli import app
from pivotspec.model import (
    MarginInfo,
    Plan,
    UncertaintySet,
    closed_form_margins,
    joint_sets,
    knots_from_arrays,
    margins_model,
    problem_from_spec,
    register,
    uncertainty_set,
    uncertainty_sets,
    unregister,
)
from pivotspec.spec import load_spec, object_geometry, with_defaults

ROOT = Path(__file__).resolve().parents[2]


class FloorPush(UncertaintySet):
    """A toy kind (tests only): a vertical force y [N] on the CoM, up ("+") or down ("-"), judged by
    the contact rows of the mass LP without its lever term, i.e. y <= b2 (B kept) and y <= b1 (A kept)."""

    name = "toy"
    si_unit = "N"
    tolerance = 1e-6
    tolerance_source = "the mass kind's tolerance"
    margins = (
        MarginInfo("toy_plus", "toy+*", "N", 1.0, "tolerable upward push"),
        MarginInfo("toy_minus", "toy-*", "N", 1.0, "tolerable downward push"),
    )

    def scale(self, prob):
        return abs(prob.mg)

    def spec_issues(self, spec):
        # a floor this slippery lets the push slide B (a toy rule: what a kind's own check looks like)
        mu_B = spec.contacts.floor.mu
        return [(("contacts", "floor", "mu"), "mu_B <= 0.5 for the toy push", mu_B)] if mu_B > 0.5 else []

    def rows(self, prob, pos, f_x, f_y):
        b1, b2 = mechanics.mass_b(pos, f_x, f_y, prob.mu_A, prob.mg)
        nonneg = mechanics.Row(-1.0, 0.0, "nonneg")
        plus = (mechanics.Row(1.0, b2, "B"), nonneg)
        minus = (mechanics.Row(1.0, b1, "A"), nonneg)
        return mechanics.MarginLP(self.name, plus, minus, {"b1": b1, "b2": b2})


@pytest.fixture
def toy():
    register(FloorPush)
    yield
    unregister("toy")


def test_the_shipped_kinds_are_registered_in_order():
    assert [u.name for u in uncertainty_sets()] == ["mass", "com", "friction"]


def test_a_registered_kind_is_compiled_checked_and_printed(toy, tmp_path):
    spec = tmp_path / "peg2-toy.yaml"
    spec.write_text(f"pivotspec: 1\nextends: {(ROOT / 'specs/peg2-bilevel-mass.yaml').as_posix()}\nname: peg2-toy\n"
                    "robustness: {uncertainty: toy}\n")  # fmt: skip
    result = CliRunner().invoke(app, ["compile-solve", str(spec), "--out", str(tmp_path / "runs")])
    assert result.exit_code == 0, result.output
    assert "toy+*" in result.output and "toy-*" in result.output  # printed in the margins table
    (run,) = (tmp_path / "runs").iterdir()
    plan = Plan.model_validate_json((run / "plan.json").read_text())
    assert plan.mpec["uncertainty"] == "toy"
    worst = plan.margins.worst["toy_plus"]
    assert worst.value > 0 and plan.mpec["t_plus"] == pytest.approx(worst.value, abs=1e-6)  # the MPEC maximised it
    cert = json.loads((run / "certificate.json").read_text())
    assert cert["verdict"] == "certified"
    checks = {c["name"]: c["verdict"] for c in cert["checks"]}
    for name in (
        "lp.toy.osqp",
        "lp.toy.clarabel",
        "lp.toy.highs",
        "margins.toy.plan",
        "margins.toy.worst",
        "mpec.y_plus",
    ):
        assert checks[name] == "pass", name
    assert {r["kind"] for r in cert["lp"]} == {"mass", "com", "friction", "toy"}


def test_an_unregistered_kind_is_a_positioned_spec_error(tmp_path):
    spec = tmp_path / "bad.yaml"
    spec.write_text(f"pivotspec: 1\nextends: {(ROOT / 'specs/peg2-bilevel-mass.yaml').as_posix()}\nname: bad\n"
                    "robustness: {uncertainty: toy}\n")  # fmt: skip
    result = CliRunner().invoke(app, ["validate", str(spec)])
    assert result.exit_code == 2
    assert "bad.yaml:4" in result.output and "expected 'none', 'mass', 'com' or 'friction'" in result.output


def test_an_unknown_kind_is_an_error_naming_the_registered_ones():
    with pytest.raises(
        KeyError, match="unknown uncertainty kind 'weight'; registered: mass, com, friction, mass[+]com"
    ):
        uncertainty_set("weight")


def test_a_registered_kind_s_spec_check_is_a_positioned_error(toy, tmp_path):
    spec = tmp_path / "slippery.yaml"
    spec.write_text(f"pivotspec: 1\nextends: {(ROOT / 'specs/peg2-bilevel-mass.yaml').as_posix()}\nname: slippery\n"
                    "contacts:\n  floor: {mu: 0.6}\nrobustness: {uncertainty: toy}\n")  # fmt: skip
    result = CliRunner().invoke(app, ["validate", str(spec)])
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert "slippery.yaml:5" in result.output and "mu_B <= 0.5 for the toy push" in result.output
    spec.write_text(spec.read_text().replace("mu: 0.6", "mu: 0.4"))
    assert CliRunner().invoke(app, ["validate", str(spec)]).exit_code == 0


@pytest.fixture(scope="module")
def gear1():
    return load_spec(ROOT / "specs/gear1-bilevel-mass.yaml")


def test_each_kind_owns_its_cap_default_and_a_box_its_proportion(gear1):
    """`with_defaults` takes every cap and joint-box proportion from its kind, and follows the spec's
    current values: the cap of a heavier part is the kind's default for it; a written cap is kept."""
    heavy = gear1.model_copy(deep=True)
    heavy.object.mass = 0.5
    capped = [u for u in uncertainty_sets() if u.cap_field]
    assert [u.cap_field for u in capped] == ["eps_max", "delta_max"]
    for spec in (gear1, heavy):
        filled, prob = with_defaults(spec), problem_from_spec(spec)
        for u in capped:
            assert getattr(filled.robustness, u.cap_field) == u.default_cap(spec) == prob.caps[u.name]
        for u in joint_sets():
            k = u.default_ratio(spec, object_geometry(spec.object))
            assert getattr(filled.robustness.joint, u.ratio_field) == k and prob.ratios[u.name] == u.ratio_si * k
    assert problem_from_spec(heavy).caps["mass"] == pytest.approx(0.5 * 9.81)
    written = gear1.model_copy(update={"robustness": gear1.robustness.model_copy(update={"delta_max": 0.05})})
    assert problem_from_spec(written).caps["friction"] == 0.05


def _static_knots(prob):
    """A trajectory of static equilibria from flat to upright (forces inside B's exact interval)."""
    theta = np.linspace(0.0, math.pi / 2 - 0.05, prob.N + 1)
    p_y = np.full_like(theta, prob.geom.w_F / 4)
    forces = []
    for th, py in zip(theta, p_y):
        lo, hi = mechanics.static_force_interval(prob.geom, th, py, prob.mu_A, prob.mu_B, prob.mu_P, prob.mg)
        forces.append(
            mechanics.static_forces_at(prob.geom, th, py, 0.5 * (lo + hi), prob.mu_A, prob.mu_B, prob.mg)
            + (0.5 * (lo + hi),)
        )
    f_nA, f_nP, f_tP, f_nB = (np.array(c) for c in zip(*forces))
    return knots_from_arrays(prob, {"theta": theta, "p_y": p_y, "f_nP": f_nP, "f_tP": f_tP, "f_nA": f_nA, "f_nB": f_nB})


def test_every_kind_s_closed_forms_are_its_lp_optima_with_its_cap(gear1):
    """The registry's rows and closed forms (what margin_rows dispatched to): each side's closed form
    is the optimum of the kind's rows, and the kind's cap row is the Problem's cap for it."""
    prob = problem_from_spec(gear1)
    kn = _static_knots(prob)
    theta = np.asarray(kn.theta)
    pos = mechanics.fk(prob.geom, theta, np.asarray(kn.p_y))
    f_x, f_y = mechanics.finger_force(theta, np.asarray(kn.f_nP), np.asarray(kn.f_tP))
    for u in uncertainty_sets():
        lp = u.rows(prob, pos, f_x, f_y)
        for side, closed in zip((lp.plus, lp.minus), u.closed_forms(prob, pos, f_x, f_y)):
            np.testing.assert_allclose(closed, mechanics.lp1d_max(side), rtol=1e-12, equal_nan=True)
            caps = [r.b for r in side if r.name == "cap"]
            assert caps == ([] if prob.caps[u.name] is None else [prob.caps[u.name]]), u.name
        assert margin_tolerance(u.name).value == u.tolerance and margin_tolerance(u.name).source == u.tolerance_source


def test_margins_are_built_from_the_registry(toy, gear1):
    """A plan's margins have every LP kind's two fields in registry order (a registered kind's too)
    and a joint box's two only for a plan of that box; plan.json is read against the registry in force."""
    prob = problem_from_spec(gear1)
    margins = closed_form_margins(prob, _static_knots(prob))
    lp_fields = [m.field for u in uncertainty_sets() for m in u.margins]
    assert lp_fields[-2:] == ["toy_plus", "toy_minus"]
    assert list(type(margins).model_fields) == [
        "knots",
        *lp_fields,
        "finger_margin",
        "eps_cap_active",
        "capped",
        "worst",
    ]
    assert margins.worst["toy_plus"].value > 0
    text = margins.model_dump_json()
    assert margins_model("mass").model_validate_json(text).model_dump_json() == text  # read back byte for byte
    box = closed_form_margins(dataclasses.replace(prob, uncertainty="mass+com"), _static_knots(prob))
    assert (
        list(type(box).model_fields)[-2:] == ["box_mc_eps", "box_mc_r"] and "box_mf_eps" not in type(box).model_fields
    )
    unregister("toy")
    try:
        with pytest.raises(pydantic.ValidationError, match="toy_plus"):  # a kind no longer registered: refused
            margins_model("mass").model_validate_json(text)
    finally:
        register(FloorPush)
    missing = json.loads(text)
    del missing["toy_minus"]
    with pytest.raises(pydantic.ValidationError, match="toy_minus"):  # every LP kind's margins are required
        margins_model("mass").model_validate(missing)


def test_registry_built_margins_pickle_to_themselves(gear1):
    """Plans cross processes (a multi-start's starts, the batch's workers): margins of a model the
    registry built, which is no module attribute, pickle back equal, in the same model, byte for byte."""
    prob = problem_from_spec(gear1)
    for uncertainty in ("mass", "mass+com"):
        margins = closed_form_margins(dataclasses.replace(prob, uncertainty=uncertainty), _static_knots(prob))
        back = pickle.loads(pickle.dumps(margins))
        assert type(back) is type(margins) and back.model_dump_json() == margins.model_dump_json()
