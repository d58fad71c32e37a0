"""The spec fields of issue 13: `objective`, `primary_fraction`, `uncertainty: [a, b]`, `joint`."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from pivotspec.cli import app
from pivotspec.model import problem_from_spec
from pivotspec.spec import load_spec, with_defaults

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


def _write(tmp_path: Path, robustness: str) -> Path:
    spec = tmp_path / "s.yaml"
    spec.write_text(f"pivotspec: 1\nextends: {(ROOT / 'specs/base/gear1.yaml').as_posix()}\nname: s\n{robustness}\n")
    return spec


@pytest.mark.parametrize("kinds", ["[mass, com]", "[com, mass]"])
def test_a_list_of_two_kinds_is_their_joint_box(tmp_path, kinds):
    spec = load_spec(_write(tmp_path, f"robustness: {{uncertainty: {kinds}}}"))
    assert spec.robustness.uncertainty == "mass+com"
    prob = problem_from_spec(spec)
    assert prob.ratios["mass+com"] == pytest.approx(
        1.3734 / 0.042
    )  # |mg| / c_x: equal fractions of weight and lever arm


def test_the_joint_proportions_can_be_set(tmp_path):
    spec = with_defaults(
        load_spec(_write(tmp_path, "robustness: {uncertainty: [mass, friction], joint: {eps_per_delta: 2.0}}"))
    )
    assert spec.robustness.joint.eps_per_delta == 2.0
    assert spec.robustness.joint.eps_per_mm == pytest.approx(1.3734 / 42)


@pytest.mark.parametrize(
    ("robustness", "line", "words"),
    [
        ("robustness: {uncertainty: [mass, foo]}", 4, "or a joint box: [mass, com], [mass, friction]"),
        (
            "robustness:\n  uncertainty: [mass, com]\n  objective: lexicographic",
            6,
            "a '+' and a '-' margin for lexicographic",
        ),
        ("robustness:\n  uncertainty: com\n  primary_fraction: 0", 6, "greater than 0"),
        ("robustness:\n  uncertainty: com\n  objective: lexi", 6, "'weighted' or 'lexicographic'"),
        ("robustness:\n  uncertainty: [mass, com]\n  joint: {eps_per_mm: -1}", 6, "greater than 0"),
    ],
)
def test_bad_fields_are_positioned_errors(tmp_path, robustness, line, words):
    spec = _write(tmp_path, robustness)
    result = runner.invoke(app, ["validate", str(spec)])
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert f"s.yaml:{line}" in result.output and words in result.output, result.output
