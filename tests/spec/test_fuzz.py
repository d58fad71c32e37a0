"""Property: any mutation of a shipped spec is either a valid spec or a spec error with a position."""

from __future__ import annotations

from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pivotspec.spec import SpecError, load_specs

ROOT = Path(__file__).resolve().parents[2]
SOURCES = sorted((ROOT / "specs").glob("*.yaml")) + sorted((ROOT / "specs/base").glob("*.yaml"))
TEXTS = [p.read_text().replace("extends: base/", f"extends: {ROOT.as_posix()}/specs/base/") for p in SOURCES]

JUNK = st.sampled_from(
    ["", "-1", "0", ".nan", ".inf", "3 kg", "84 mm", "[", "]", "{", "}", ":", "- ", "\t", "&a", "*a", "!!str",
     "yes", "null", "~", "'", '"', "#", "1e999", "-0.0", "90 deg", "box", "peg", "mass", "\x00", "é", "  "]
)  # fmt: skip


@st.composite
def mutated(draw):
    lines = draw(st.sampled_from(TEXTS)).splitlines()
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(lines) - 1))
        op = draw(st.sampled_from(["replace_value", "delete", "insert", "duplicate", "indent", "junk_char"]))
        line = lines[i]
        if op == "replace_value" and ":" in line:
            lines[i] = line.split(":", 1)[0] + ": " + draw(st.one_of(JUNK, st.text(max_size=8), st.floats().map(str)))
        elif op == "delete":
            del lines[i]
            if not lines:
                lines = [""]
        elif op == "insert":
            lines.insert(i, draw(JUNK) + draw(st.text(max_size=10)))
        elif op == "duplicate":
            lines.insert(i, line)
        elif op == "indent":
            lines[i] = "  " + line
        else:
            j = draw(st.integers(0, len(line)))
            lines[i] = line[:j] + draw(JUNK) + line[j:]
    return "\n".join(lines) + "\n"


# no per-example deadline: the first example builds pint's unit registry (seconds on a loaded
# machine) and hypothesis would call that timing flaky; hangs are excluded by the loader's bounds
# on size, depth and alias expansion, which tests/spec/test_bad_specs.py exercises
@settings(
    max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow]
)
@given(text=mutated())
def test_mutation_is_valid_or_positioned_error(tmp_path, text):
    path = tmp_path / "mutant.yaml"
    path.write_bytes(text.encode("utf-8", "surrogatepass"))
    try:
        specs = load_specs(path)
    except SpecError as exc:
        assert exc.issues
        for issue in exc.issues:
            assert issue.position.file and issue.position.line >= 1 and issue.position.column >= 1
            assert issue.message
    else:
        assert specs and all(s.object.mass > 0 for s in specs)
