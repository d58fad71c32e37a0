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
    assert sorted(CASES) == sorted(p.name for p in BAD.glob("*.yaml") if p.name != "cases.yaml" and ".base." not in p.name and p.name != "extends-cycle-b.yaml")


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
    result = runner.invoke(app, ["validate", str(BAD / "zero-mass.yaml"), str(BAD / "inf.yaml"), "specs/gear1-benchmark.yaml"])
    assert result.exit_code == 2
    assert "zero-mass.yaml:6" in result.output and "inf.yaml:5" in result.output
    assert "valid specs" in result.output and "140 g" in result.output  # the valid file is still summarised
    assert "2 of 3 spec file(s) invalid" in result.output


def test_several_errors_in_one_file_are_collected(tmp_path):
    path = tmp_path / "many.yaml"
    path.write_text("pivotspec: 1\nname: many\nobject: {shape: box, mass: -1 g, length: 3 kg, width: 0}\ntask: {horizon: x}\n")
    result = validate(path)
    assert result.exit_code == 2
    for field in ("object.mass", "object.length", "object.width", "task.horizon"):
        assert f": {field}: " in result.output
