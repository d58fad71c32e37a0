"""Shipped specs, the spec language's semantics (units, defaults, extends, sweeps) and its schema."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from pivotspec.cli import app
from pivotspec.model import problem_from_spec
from pivotspec.spec import SpecError, field_exists, load_spec, load_specs, with_defaults
from pivotspec.spec.schema import json_schema_text

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted((ROOT / "specs").glob("*.yaml"))
runner = CliRunner()


def test_twelve_shipped_specs_validate():
    names = {p.stem for p in SHIPPED}
    assert names == {
        f"{o}-{v}" for o in ("gear1", "gear2", "peg1", "peg2") for v in ("benchmark", "bilevel-mass", "bilevel-com")
    }
    result = runner.invoke(app, ["validate", *map(str, SHIPPED), str(ROOT / "specs/sweeps/gear1-mass-mismatch.yaml")])
    assert result.exit_code == 0, result.output


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_spec_matches_table_one(path):
    spec = load_spec(path)
    obj, kind = path.stem.split("-", 1)
    mass = {"gear1": 0.140, "gear2": 0.100, "peg1": 0.045, "peg2": 0.085}[obj]
    assert spec.object.mass == pytest.approx(mass)
    assert spec.task.horizon == (60 if obj.startswith("gear") else 15)
    assert spec.robustness.uncertainty == {"benchmark": "none", "bilevel-mass": "mass", "bilevel-com": "com"}[kind]
    assert (spec.contacts.wall.mu, spec.contacts.floor.mu, spec.contacts.finger.mu) == (0.3, 0.3, 0.8)
    assert spec.robustness.alpha == 0.001 and spec.task.goal.theta == pytest.approx(math.pi / 2)
    first = path.read_text().splitlines()[0]
    assert first == "# yaml-language-server: $schema=../schema/pivotspec.schema.json"


def test_units_and_dependent_defaults_are_si():
    spec = with_defaults(load_spec(ROOT / "specs/gear1-bilevel-mass.yaml"))
    assert (spec.object.length, spec.object.width) == pytest.approx((0.084, 0.020))
    assert spec.mg == pytest.approx(-1.3734)
    assert spec.task.start.p_y == pytest.approx(0.005)  # w/4 (model.md 2.3)
    assert spec.task.limits.f_P_max == pytest.approx(13.734) and spec.task.limits.f_u == pytest.approx(13.734)
    assert spec.task.limits.omega_max == pytest.approx(3 * (math.pi / 2) / 6.0)
    assert spec.robustness.eps_max == pytest.approx(1.3734)
    assert (spec.robustness.margin_knots.first, spec.robustness.margin_knots.last) == (1, 60)


@pytest.mark.parametrize(("origin", "start", "goal"), [("top", 0.015, 0.008), ("centre", -0.005, 0.002)])
def test_a_p_y_origin_is_folded_away_in_the_problem(tmp_path, origin, start, goal):
    """model.md 6 #4: the same finger positions written from the top edge (measured down) or the
    centre give the Problem of the bottom origin (the 20 mm face: 5 mm and 12 mm from its bottom)."""
    base = ROOT / "specs/gear1-bilevel-mass.yaml"
    written = tmp_path / f"{origin}.yaml"
    written.write_text(
        f"pivotspec: 1\nextends: {base}\ntask:\n  p_y_origin: {origin}\n  start: {{p_y: {start}}}\n"
        f"  goal: {{p_y: {goal}}}\n"
    )
    prob = problem_from_spec(load_spec(written))
    assert (prob.p_y_start, prob.p_y_goal) == pytest.approx((0.005, 0.012), abs=1e-15)
    assert problem_from_spec(load_spec(base)).p_y_start == pytest.approx(prob.p_y_start, abs=1e-15)  # the default w_F/4
    off = tmp_path / f"{origin}-off.yaml"
    off.write_text(
        f"pivotspec: 1\nextends: {base}\ntask:\n  p_y_origin: {origin}\n"
        f"  start: {{p_y: {0.021 if origin == 'top' else 0.011}}}\n"
    )
    with pytest.raises(SpecError, match="on the far face"):
        load_spec(off)


def test_a_spec_keeps_what_the_user_wrote_and_defaults_follow_edits():
    spec = load_spec(ROOT / "specs/gear1-bilevel-mass.yaml")
    assert spec.task.limits.f_u is None and spec.robustness.eps_max is None  # not written: not baked in
    spec.object.mass = 0.5
    prob = problem_from_spec(spec)
    weight = 0.5 * 9.81
    assert prob.mg == pytest.approx(-weight)
    assert (prob.f_u, prob.f_P_max) == pytest.approx((10 * weight, 10 * weight))
    assert prob.caps["mass"] == pytest.approx(weight)  # eps_max = |mg| for the new mass
    spec.task.horizon = 30
    prob = problem_from_spec(spec)
    assert prob.margin_knots == tuple(range(1, 31)) and prob.omega_max == pytest.approx(3 * (math.pi / 2) / 3.0)


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_extends_deep_merges_and_child_wins(tmp_path):
    write(
        tmp_path,
        "base.yaml",
        "pivotspec: 1\nobject: {shape: box, mass: 140 g, length: 84 mm, width: 20 mm}\n"
        "task: {horizon: 30, dt: 0.2 s}\n",
    )
    child = write(
        tmp_path,
        "child.yaml",
        "pivotspec: 1\nextends: base.yaml\nname: c\ntask: {horizon: 40}\nobject: {mass: 150 g}\n",
    )
    spec = load_spec(child)
    assert spec.task.horizon == 40 and spec.task.dt == pytest.approx(0.2)  # merged, not replaced
    assert spec.object.mass == pytest.approx(0.150) and spec.object.length == pytest.approx(0.084)


def test_extends_list_merges_in_order(tmp_path):
    write(
        tmp_path,
        "a.yaml",
        "pivotspec: 1\nobject: {shape: box, mass: 140 g, length: 84 mm, width: 20 mm}\ntask: {horizon: 30}\n",
    )
    write(tmp_path, "b.yaml", "pivotspec: 1\ntask: {horizon: 50}\n")
    spec = load_spec(write(tmp_path, "c.yaml", "pivotspec: 1\nextends: [a.yaml, b.yaml]\nname: c\n"))
    assert spec.task.horizon == 50


def test_error_in_base_keeps_base_position(tmp_path):
    write(
        tmp_path,
        "base.yaml",
        "pivotspec: 1\n\nobject: {shape: box, mass: 140 g, length: 84 mm, width: 20 mm}\ntask: {horizon: -3}\n",
    )
    with pytest.raises(SpecError) as exc:
        load_spec(write(tmp_path, "child.yaml", "pivotspec: 1\nextends: base.yaml\nname: c\n"))
    (issue,) = exc.value.issues
    assert issue.position.file.endswith("base.yaml") and issue.position.line == 4 and issue.field == "task.horizon"


def test_sweep_expands_cartesian_product_in_order():
    variants = load_specs(ROOT / "specs/sweeps/gear1-mass-mismatch.yaml")
    assert [(v.object.mass, v.robustness.uncertainty) for v in variants] == [
        (pytest.approx(m), u) for m in (0.100, 0.110, 0.140, 0.170) for u in ("none", "mass")
    ]
    assert len({v.name for v in variants}) == 8
    # dependent defaults follow the swept mass
    assert with_defaults(variants[0]).task.limits.f_P_max == pytest.approx(10 * 0.100 * 9.81)


def test_sweep_range(tmp_path):
    base = (ROOT / "specs/base/gear1.yaml").as_posix()
    path = write(
        tmp_path,
        "s.yaml",
        f"pivotspec: 1\nextends: {base}\nname: r\nsweep:\n  task.dt: {{start: 50 ms, stop: 150 ms, num: 3}}\n",
    )
    assert [v.task.dt for v in load_specs(path)] == pytest.approx([0.05, 0.10, 0.15])


def test_a_sweep_range_keeps_its_unit_for_the_field_to_check(tmp_path):
    """A range was turned into bare SI numbers first: a mass from 1 m to 2 m was 1 to 2 kg, and
    1 g to 2 m was valid. Its values now reach the field with their SI unit, named by the number."""
    base = (ROOT / "specs/base/gear1.yaml").as_posix()
    head = f"pivotspec: 1\nextends: {base}\nname: r\nsweep:\n"
    good = write(
        tmp_path,
        "good.yaml",
        head + "  object.mass: {start: 100 g, stop: 200 g, num: 3}\n  task.dt: {start: 0.05, stop: 0.1, num: 2}\n",
    )
    variants = load_specs(good)
    assert [(v.object.mass, v.task.dt) for v in variants] == [
        (m, dt) for m in (0.1, 0.15000000000000002, 0.2) for dt in (0.05, 0.1)
    ]
    assert variants[0].name == "r--mass=0.1--dt=0.05"  # the names of before
    for name, body, message in [
        (
            "metres.yaml",
            "  object.mass: {start: 1 m, stop: 2 m, num: 3}\n",
            "object.mass: cannot read '1.0 meter'; expected a mass",
        ),
        (
            "mixed.yaml",
            "  object.mass: {start: 1 g, stop: 2 m, num: 3}\n",
            "sweep.object.mass: start '1 g' and stop '2 m' are quantities of different kinds",
        ),
    ]:
        result = runner.invoke(app, ["validate", str(write(tmp_path, name, head + body))])
        assert result.exit_code == 2, result.output
        assert f"{name}:5:3: {message}" in result.output, result.output


def test_field_exists_knows_the_language():
    data = {"object": {"shape": "peg", "rectangles": [{}, {}]}}
    assert field_exists(data, ("object", "rectangles", 1, "width"))
    assert field_exists(data, ("robustness", "margin_knots", "last"))
    assert not field_exists(data, ("object", "length"))  # a peg has no single length
    assert not field_exists(data, ("object", "rectangles", 5, "width"))
    assert not field_exists(data, ("task", "horizon", "x"))


def test_show_prints_resolved_si_yaml():
    result = runner.invoke(app, ["show", str(ROOT / "specs/peg2-bilevel-mass.yaml")])
    assert result.exit_code == 0, result.output
    shown = yaml.safe_load(result.output)
    assert shown["object"]["mass"] == pytest.approx(0.085) and shown["task"]["start"]["p_y"] == pytest.approx(0.0025)
    assert "extends" not in shown


def test_committed_schema_is_in_sync(tmp_path):
    committed = (ROOT / "schema/pivotspec.schema.json").read_text()
    assert committed == json_schema_text(), "run `pivotspec schema -o schema/pivotspec.schema.json`"
    out = tmp_path / "schema.json"
    assert runner.invoke(app, ["schema", "-o", str(out)]).exit_code == 0
    schema = json.loads(out.read_text())
    assert schema["properties"]["robustness"] and schema["additionalProperties"] is False


def test_python_dash_m_works():
    import subprocess
    import sys

    proc = subprocess.run(
        [sys.executable, "-m", "pivotspec", "validate", str(SHIPPED[0])], check=False, capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stderr
