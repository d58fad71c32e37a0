"""A kind registered from outside the package is compiled, solved, checked and printed, with no
other file touched (issue 8: the registry of uncertainty sets)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from pivotspec import mechanics
from pivotspec.cli import app
from pivotspec.model import MarginInfo, Plan, UncertaintySet, register, uncertainty_sets, unregister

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
    for name in ("lp.toy.osqp", "lp.toy.clarabel", "lp.toy.highs", "margins.toy.plan", "margins.toy.worst", "mpec.y_plus"):
        assert checks[name] == "pass", name
    assert {r["kind"] for r in cert["lp"]} == {"mass", "com", "friction", "toy"}


def test_an_unregistered_kind_is_a_positioned_spec_error(tmp_path):
    spec = tmp_path / "bad.yaml"
    spec.write_text(f"pivotspec: 1\nextends: {(ROOT / 'specs/peg2-bilevel-mass.yaml').as_posix()}\nname: bad\n"
                    "robustness: {uncertainty: toy}\n")  # fmt: skip
    result = CliRunner().invoke(app, ["validate", str(spec)])
    assert result.exit_code == 2
    assert "bad.yaml:4" in result.output and "expected 'none', 'mass', 'com' or 'friction'" in result.output
