"""Every margins table says which finger pairing its plan used (no solve: a hand-written plan)."""

from __future__ import annotations

from pathlib import Path

import pytest
from rich.console import Console

from pivotspec.batch.summary import PAIRING, columns, summary_table, variant_row
from pivotspec.batch.variants import Variant
from pivotspec.cli.plan import margins_table
from pivotspec.compile.initial import quasi_static_sweep
from pivotspec.model import Intervals, Plan, closed_form_margins, knots_from_arrays, problem_from_spec
from pivotspec.model.constraints import plan_pairing
from pivotspec.spec import load_spec, with_defaults

ROOT = Path(__file__).resolve().parents[2]


def _spec(pairing: str):
    spec = load_spec(ROOT / "specs/peg2-benchmark.yaml")
    return spec.model_copy(update={"task": spec.task.model_copy(update={"finger_pairing": pairing})})


def _plan(pairing: str) -> Plan:
    spec = _spec(pairing)
    prob = problem_from_spec(spec)
    v = quasi_static_sweep(prob)
    knots = knots_from_arrays(prob, v)
    return Plan(
        status="optimal",
        spec=with_defaults(spec).model_dump(mode="json"),
        knots=knots,
        intervals=Intervals(
            omega=v["omega"].tolist(), p_dot_plus=v["p_dot_plus"].tolist(), p_dot_minus=v["p_dot_minus"].tolist()
        ),
        margins=closed_form_margins(prob, knots),
    )


def _text(renderable) -> str:
    console = Console(width=200, record=True)
    console.print(renderable)
    return console.export_text()


@pytest.mark.parametrize("pairing, knot", [("implicit", "k+1"), ("explicit", "k")])
def test_compile_solve_margins_table_names_the_pairing(pairing, knot):
    assert f"finger pairing {pairing} (interval k with knot {knot})" in _text(margins_table(_plan(pairing)))


def test_hand_written_plan_without_the_field_gets_the_default():
    from pivotspec.spec.models import Task

    assert plan_pairing({"task": {}}) == plan_pairing(
        {"task": {"finger_pairing": Task.model_fields["finger_pairing"].default}}
    )


@pytest.mark.parametrize("pairing", ["implicit", "explicit"])
def test_batch_summary_has_the_pairing(pairing, tmp_path):
    variant = Variant(spec=_spec(pairing), source=ROOT / "specs/peg2-benchmark.yaml", profile="pivoting", key="k")
    row = variant_row(variant, {"status": "optimal", "verdict": "certified"}, ROOT)
    assert row[PAIRING] == pairing and PAIRING in columns([variant])
    assert pairing in _text(summary_table([row], "batch"))
