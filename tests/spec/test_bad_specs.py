"""The bad-spec corpus: every bad input exits 2 with its file, line and a clear message."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from pivotspec.cli import app

BAD = Path(__file__).parent / "bad"
CASES = yaml.safe_load((BAD / "cases.yaml").read_text())
runner = CliRunner()


def validate(path: Path):
    return runner.invoke(app, ["validate", str(path)], catch_exceptions=False)


def assert_points_at(output: str, file: str, line: int, message: str, field: str | None = None) -> None:
    pattern = rf"{re.escape(file)}:{line}:\d+: " + (rf"{re.escape(field)}: " if field else "")
    assert re.search(pattern, output), f"no error at {file}:{line} ({field}) in:\n{output}"
    assert message in output, f"message {message!r} not in:\n{output}"
    assert "Traceback" not in output


def test_corpus_is_large_enough():
    assert len(CASES) >= 25
    assert sorted(CASES) == sorted(
        p.name
        for p in BAD.glob("*.yaml")
        if p.name != "cases.yaml" and ".base." not in p.name and p.name != "extends-cycle-b.yaml"
    )


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_spec(name):
    case = CASES[name]
    result = validate(BAD / name)
    assert result.exit_code == 2, result.output
    assert_points_at(result.output, case.get("file", name), case["line"], case["message"], case.get("field"))


@pytest.mark.parametrize(
    "content, line, message",
    [
        (b"pivotspec: 1\nname: x\n\x00\x01\x02binary", 3, "binary data"),
        (b"pivotspec: 1\nname: caf\xe9\n", 2, "not UTF-8"),
        (b"pivotspec: 1\nname: \x07bell\n", 2, "unprintable character"),
    ],
)
def test_garbage_bytes(tmp_path, content, line, message):
    path = tmp_path / "garbage.yaml"
    path.write_bytes(content)
    result = validate(path)
    assert result.exit_code == 2
    assert_points_at(result.output, "garbage.yaml", line, message)


def test_missing_file(tmp_path):
    result = validate(tmp_path / "nope.yaml")
    assert result.exit_code == 2
    assert_points_at(result.output, "nope.yaml", 1, "file not found")


def test_all_errors_of_all_files_are_reported():
    result = runner.invoke(
        app, ["validate", str(BAD / "zero-mass.yaml"), str(BAD / "inf.yaml"), "specs/gear1-benchmark.yaml"]
    )
    assert result.exit_code == 2
    assert "zero-mass.yaml:6" in result.output and "inf.yaml:5" in result.output
    assert "valid specs" in result.output and "140 g" in result.output  # the valid file is still summarised
    assert "2 of 3 spec file(s) invalid" in result.output


def test_several_errors_in_one_file_are_collected(tmp_path):
    path = tmp_path / "many.yaml"
    path.write_text(
        "pivotspec: 1\nname: many\nobject: {shape: box, mass: -1 g, length: 3 kg, width: 0}\ntask: {horizon: x}\n"
    )
    result = validate(path)
    assert result.exit_code == 2
    for field in ("object.mass", "object.length", "object.width", "task.horizon"):
        assert f": {field}: " in result.output


HEAD = "pivotspec: 1\nextends: {base}\nname: huge\n"


@pytest.mark.parametrize(
    "body, line, field, message",
    [
        ("object: {mass: 1" + "0" * 400 + "}\n", 4, "object.mass", "expected a finite mass"),
        (
            "object: {mass: 1" + "0" * 5000 + "}\n",
            4,
            "object.mass",
            "an integer of 5001 digits; expected a number of at most 4300 digits",
        ),
        ("sweep:\n  object.mass: [0.1, 1" + "0" * 5000 + "]\n", 5, "sweep.object.mass[1]", "an integer of 5001 digits"),
        ("task: {horizon: 2" + "0" * 5000 + "}\n", 4, "task.horizon", "an integer of 5001 digits"),
    ],
    ids=["400-digits", "5000-digits", "5000-digits-in-sweep", "5000-digit-int-field"],
)
@pytest.mark.parametrize("command", ["validate", "show", "compile-solve", "batch"])
def test_huge_integers_are_spec_errors_in_every_command(tmp_path, command, body, line, field, message):
    path = tmp_path / "huge.yaml"
    path.write_text(HEAD.format(base=BAD.parents[2] / "specs/base/gear1.yaml") + body)
    others = [str(BAD / "zero-mass.yaml")] if command == "batch" else []
    extra = ["--out", str(tmp_path / "batch")] if command == "batch" else []
    result = runner.invoke(app, [command, *extra, str(path), *others])
    assert result.exit_code == 2, result.output
    assert_points_at(result.output, "huge.yaml", line, message, field)
    if command == "batch":  # the other file's errors are still listed
        assert_points_at(result.output, "zero-mass.yaml", 6, "greater than 0", "object.mass")


def test_extends_through_a_symlink_loop(tmp_path):
    (tmp_path / "a.yaml").symlink_to("b.yaml")
    (tmp_path / "b.yaml").symlink_to("a.yaml")
    spec = tmp_path / "loop.yaml"
    spec.write_text("pivotspec: 1\nname: loop\nextends: a.yaml\n")
    result = validate(spec)
    assert result.exit_code == 2, result.output
    assert_points_at(result.output, "loop.yaml", 3, "cannot open base spec 'a.yaml'", "extends")


def test_a_solver_name_too_long_for_a_file_name(tmp_path):
    spec = tmp_path / "long.yaml"
    spec.write_text(HEAD.format(base=BAD.parents[2] / "specs/base/gear1.yaml") + f"solver: {'a' * 300}\n")
    result = validate(spec)
    assert result.exit_code == 2, result.output
    assert_points_at(result.output, "long.yaml", 4, "the name of a solver profile in solvers/", "solver")
