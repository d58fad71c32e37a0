"""Issue 9 item 3: off a terminal, machine-readable output is exact and tables are never wrapped; a
reader that goes away (`| head`) changes nothing but what it reads."""

from __future__ import annotations

import json
import os
import subprocess

import pytest
import yaml
from hardening_support import PIVOTSPEC, ROOT, run_cli, spec_over

from pivotspec.spec import load_spec, with_defaults
from pivotspec.spec.schema import json_schema

LONG_NAME = "gear1-benchmark-with-a-name-much-longer-than-eighty-columns-of-a-terminal-would-show-whole"


def test_schema_through_a_pipe_is_json():
    result = run_cli("schema")
    assert result.returncode == 0
    assert json.loads(result.stdout) == json_schema()


def test_show_of_a_long_description_is_the_resolved_spec(tmp_path):
    description = "a description: with colons, #hashes and 'quotes' " * 10
    path = spec_over(tmp_path, "long", "specs/gear1-benchmark.yaml", f"description: {json.dumps(description)}\n")
    result = run_cli("show", str(path))
    assert result.returncode == 0, result.stderr
    shown = yaml.safe_load(result.stdout)
    assert shown == with_defaults(load_spec(path)).model_dump(mode="json", exclude={"sweep"})
    assert shown["description"] == description
    assert "\x1b[" not in result.stdout  # no styles


def test_validate_table_keeps_names_whole(tmp_path):
    path = spec_over(tmp_path, LONG_NAME, "specs/gear1-benchmark.yaml", "")
    result = run_cli("validate", str(path), "specs/gear1-bilevel-mass.yaml")
    assert result.returncode == 0, result.stderr
    rows = [line for line in result.stdout.splitlines() if "140 g" in line]
    assert len(rows) == 2, result.stdout  # one line per spec: no row split over lines
    assert LONG_NAME in rows[0] and "gear1-bilevel-mass" in rows[1]
    assert "\x1b[" not in result.stdout


def _to_a_gone_reader(*args: str, both: bool) -> subprocess.CompletedProcess:
    """`pivotspec ARGS | true` at its worst: the pipe's reader is gone before the first write, so
    every write fails (EPIPE). `both`: stderr into the same pipe (`2>&1 |`)."""
    read, write = os.pipe()
    os.close(read)
    try:
        return subprocess.run(
            [*PIVOTSPEC, *args],
            check=False,
            cwd=ROOT,
            stdout=write,
            stderr=write if both else subprocess.PIPE,
            text=True,
            timeout=120,
        )
    finally:
        os.close(write)


@pytest.mark.parametrize("spec, code", [("specs/gear1-benchmark.yaml", 0), ("specs/no-such-spec.yaml", 2)])
def test_a_gone_reader_keeps_the_exit_code(spec, code):
    result = _to_a_gone_reader("validate", spec, both=True)
    assert result.returncode == code  # Click made it 1: `set -o pipefail` reported a good spec as failed


def test_a_gone_reader_does_not_stop_a_solve(tmp_path):
    result = _to_a_gone_reader(
        "compile-solve", "specs/peg1-benchmark.yaml", "--no-check", "--no-figures", "-o", str(tmp_path), both=False
    )
    assert result.returncode == 0 and result.stderr == ""
    (run,) = tmp_path.iterdir()
    assert json.loads((run / "run.json").read_text())["status"] == "optimal"


@pytest.mark.parametrize("closed", [1, 2])
@pytest.mark.parametrize("spec, code", [("specs/gear1-benchmark.yaml", 0), ("specs/no-such-spec.yaml", 2)])
def test_a_closed_descriptor_is_a_gone_reader(closed, spec, code):
    """`pivotspec validate SPEC >&-` (or `2>&-`): Python starts with no sys.stdout, which was a traceback and exit 1."""
    result = subprocess.run(
        [*PIVOTSPEC, "validate", spec],
        check=False,
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
        preexec_fn=lambda: os.close(closed),
    )
    assert result.returncode == code
    assert "Traceback" not in result.stdout + result.stderr
