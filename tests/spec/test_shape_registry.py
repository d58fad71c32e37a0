"""The registry of shapes (issue 28): a shape defined outside the package, here a staircase of three
stacked rectangles, is validated, compiled and solved, checked, replayed and reported with no file
of the package touched; the shipped shapes and their messages are the registry's."""

from __future__ import annotations

import json
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
import pytest
from pydantic import Field
from typer.testing import CliRunner

from pivotspec import mechanics
from pivotspec.cli import app
from pivotspec.model import Plan, problem_from_spec
from pivotspec.replay import load_replay_profile
from pivotspec.replay.scene import Scene, TrueParams, make_client
from pivotspec.spec import Spec, SpecError, load_spec
from pivotspec.spec.schema import json_schema
from pivotspec.spec.shapes import Depth, Shape, ShapeIssue, register, shape_names, unregister
from pivotspec.spec.shapes.peg import Rectangle

ROOT = Path(__file__).resolve().parents[2]
MM = 1e-3
LAYERS = ((100, 16), (50, 8), (20, 6))  # (length, width) [mm], bottom first


class Steps(Shape):
    """A toy shape (tests only): layers stacked along y_B on the wall face, each shorter than the one
    below, so the bottom layer's far end is the finger face (a staircase seen from the side)."""

    size_field: ClassVar[str] = "layers"

    shape: Literal["steps"] = Field(description="side-view shape")
    layers: list[Rectangle] = Field(min_length=2, max_length=4, description="layers from the floor up")
    depth: Depth = 0.02

    def rects(self) -> list[mechanics.Rect]:
        """The layers as rectangles on the wall face, bottom first [m]."""
        rects, y = [], 0.0
        for layer in self.layers:
            rects.append(mechanics.Rect(0.0, y, layer.length, layer.width))
            y += layer.width
        return rects

    def geometry(self) -> mechanics.Geometry:
        return mechanics.rects_geometry(self.rects(), far=0)

    def dimensions(self) -> str:
        return " / ".join(f"{r.length * 1e3:g}x{r.width * 1e3:g}" for r in self.layers) + " mm"

    def issues(self) -> list[ShapeIssue]:
        lengths = [r.length for r in self.layers]
        if all(length < lengths[0] for length in lengths[1:]):
            return []
        return [
            (
                ("layers",),
                "a bottom layer longer than every layer above it (its far end is the finger face)",
                ", ".join(f"{v * 1e3:g} mm" for v in lengths),
            )
        ]


def _steps_yaml(tmp_path: Path, layers=LAYERS, name: str = "steps-mass") -> Path:
    """A short (N = 15) execution-limited mass plan of the staircase: 60 g, the finger 10 mm up."""
    rows = "".join(f"    - {{length: {l} mm, width: {w} mm}}\n" for l, w in layers)
    path = tmp_path / f"{name}.yaml"
    path.write_text(
        f"pivotspec: 1\nextends: [{(ROOT / 'specs/base/common.yaml').as_posix()}, "
        f"{(ROOT / 'specs/exec/limits.yaml').as_posix()}]\n"
        f"name: {name}\nobject:\n  shape: steps\n  mass: 60 g\n  layers:\n{rows}  depth: 30 mm\n"
        "task: {horizon: 15, start: {p_y: 10 mm}}\nrobustness: {uncertainty: mass}\n"
    )
    return path


@pytest.fixture
def steps():
    register(Steps)
    yield Steps
    unregister("steps")


def test_the_shipped_shapes_are_registered_in_order():
    assert shape_names() == ["box", "peg"]


def test_a_name_is_registered_once(steps):
    with pytest.raises(ValueError, match="'steps' is already registered"):
        register(Steps)


def test_an_unknown_shape_lists_the_registered_ones(tmp_path):
    path = tmp_path / "ball.yaml"
    path.write_text("pivotspec: 1\nname: ball\nobject: {shape: steps, mass: 1 kg}\n")
    with pytest.raises(SpecError) as exc:
        load_spec(path)
    (issue,) = exc.value.issues
    assert (
        issue.position.line == 3
        and issue.field == "object"
        and issue.message == "unknown shape; expected 'box' or 'peg'"
    )


def test_the_toy_shape_is_part_of_the_spec_language(steps, tmp_path):
    spec = load_spec(_steps_yaml(tmp_path))
    assert isinstance(spec.object, Steps) and spec.object.dimensions() == "100x16 / 50x8 / 20x6 mm"
    schema = json_schema()
    assert schema["properties"]["object"]["discriminator"]["mapping"]["steps"] == "#/$defs/Steps"
    assert schema["$defs"]["Steps"]["required"] == ["shape", "mass", "layers"]  # `pivotspec schema` describes it
    bad = tmp_path / "ball.yaml"
    bad.write_text("pivotspec: 1\nname: ball\nobject: {shape: ball, mass: 1 kg}\n")
    with pytest.raises(SpecError, match="expected 'box', 'peg' or 'steps'"):
        load_spec(bad)


def test_the_toy_shapes_own_checks_name_its_field_and_line(steps, tmp_path):
    with pytest.raises(SpecError) as exc:
        load_spec(_steps_yaml(tmp_path, ((50, 16), (60, 8), (20, 6)), name="steps-overhang"))
    (issue,) = exc.value.issues
    assert issue.field == "object.layers" and issue.position.line == 7  # the `layers:` line
    assert "bottom layer longer" in issue.message and "50 mm, 60 mm, 20 mm" in str(issue)
    # a shape that words no check of its own gets its geometry's reason, at its size field
    overhang = Steps.model_validate(
        {"shape": "steps", "mass": 0.06, "layers": [{"length": 0.05, "width": 0.016}, {"length": 0.06, "width": 0.008}]}
    )
    ((path, why, value),) = Shape.issues(overhang)
    assert (
        path == ("layers",)
        and "the far end of rectangle 0, must be the part's far end" in why
        and value == "50x16 / 60x8 mm"
    )
    with pytest.raises(SpecError) as exc:
        load_spec(_steps_yaml(tmp_path, ((100, 16), (50, -8), (20, 6)), name="steps-negative"))
    (issue,) = exc.value.issues
    assert issue.field == "object.layers[1].width" and issue.position.line == 9 and "greater than 0" in issue.message


def test_the_geometry_is_built_from_the_shapes_rectangles(steps, tmp_path):
    """A, the finger face and the CoM of the staircase, from its layers' sizes by hand [mm]."""
    geom = problem_from_spec(load_spec(_steps_yaml(tmp_path))).geom
    areas = [l * w for l, w in LAYERS]
    tops = np.cumsum([w for _, w in LAYERS])
    c_x = sum(a * l / 2 for a, (l, _) in zip(areas, LAYERS)) / sum(areas)
    c_y = sum(a * (top - w / 2) for a, top, (_, w) in zip(areas, tops, LAYERS)) / sum(areas)
    assert (geom.w_wall, geom.L, geom.y_F, geom.w_F) == pytest.approx((30 * MM, 100 * MM, 0.0, 16 * MM), abs=1e-15)
    assert (geom.c_x, geom.c_y) == pytest.approx((c_x * MM, c_y * MM), rel=1e-12)
    assert [r.y for r in geom.rects] == pytest.approx([0.0, 16 * MM, 24 * MM]) and geom.extent == pytest.approx(
        (0, 0.1, 0, 0.03)
    )


def test_the_replay_scene_is_made_of_the_shapes_rectangles(steps, tmp_path):
    geom = load_spec(_steps_yaml(tmp_path)).object.geometry()
    bc = make_client(load_replay_profile("default").engine)
    try:
        scene = Scene(bc, geom, 0.03, TrueParams(0.06, 0.0, 0.0, 0.3, 0.3, 0.8))
        boxes = sorted(tuple(np.round(np.asarray(d[3]) / MM, 9)) for d in bc.getCollisionShapeData(scene.part, -1))
    finally:
        bc.disconnect()
    assert boxes == sorted((float(l), 30.0, float(w)) for l, w in LAYERS)  # full extents: length, depth, width


def test_the_toy_shape_is_solved_checked_replayed_and_reported(steps, tmp_path):
    runner = CliRunner()
    result = runner.invoke(app, ["compile-solve", str(_steps_yaml(tmp_path)), "--out", str(tmp_path / "runs")])
    assert result.exit_code == 0, result.output  # certified
    (run,) = (tmp_path / "runs").iterdir()
    plan = Plan.model_validate_json((run / "plan.json").read_text())
    assert Spec.model_validate(plan.spec).object == load_spec(_steps_yaml(tmp_path)).object
    assert plan.margins.worst["eps_plus"].value > 0  # robust to a lighter part
    result = runner.invoke(app, ["check", str(run)])
    assert result.exit_code == 0 and "certified" in result.output, result.output
    result = runner.invoke(app, ["replay", str(run), "--trials", "1", "--frames", "0", "--workers", "1"])
    assert result.exit_code == 0, result.output
    (trial,) = json.loads((run / "trials.json").read_text())["trials"]
    assert trial["pivoted"] and trial["as_planned"], trial["reason"]  # the three-box body pivots as planned
    result = runner.invoke(app, ["report", str(run)])
    assert result.exit_code == 0, result.output
    assert (run / "report-filmstrip.png").stat().st_size > 0 and "steps-mass" in (run / "report.md").read_text()
