"""Output options are refused before any work when they cannot be used, and the paths a user gave
are printed as given (rich markup in a path was read as styling, or raised MarkupError)."""

from __future__ import annotations

import pytest
from hardening_support import ROOT, run_cli

from pivotspec.solve.backends import find_ampl_ipopt


def test_a_path_with_brackets_is_printed_as_given(tmp_path):
    out = tmp_path / "[bold]o"
    res = run_cli("compile-solve", "specs/peg1-benchmark.yaml", "--no-check", "--no-figures", "--out", str(out))
    assert res.returncode == 0, res.stderr
    assert f"run directory: {out}/peg1-benchmark-" in res.stdout, res.stdout  # it printed .../o/peg1-...
    assert len(list(out.glob("peg1-benchmark-*/plan.json"))) == 1
    res = run_cli("schema", "-o", str(tmp_path / "[/]nope" / "x.json"))
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr
    assert f"cannot write {tmp_path}/[/]nope/x.json" in res.stderr, res.stderr


def test_an_output_folder_that_is_a_file_is_refused_before_planning(tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("")
    res = run_cli(
        "study", "mass-mismatch", "specs/peg1-benchmark.yaml", "--out", str(afile), "--trials", "1", timeout=60
    )
    assert res.returncode == 2, res.stderr  # was FileExistsError's traceback, after planning
    assert f"--out {afile}: cannot create it ({afile} is not a folder)" in res.stderr, res.stderr
    assert list(tmp_path.iterdir()) == [afile]


@pytest.mark.skipif(find_ampl_ipopt() is not None, reason="an AMPL ipopt is installed here")
def test_a_profile_that_needs_ampl_says_so_without_one(tmp_path):
    profile = tmp_path / "ampl.yaml"
    profile.write_text((ROOT / "solvers" / "pivoting.yaml").read_text().replace("backend: auto", "backend: ampl"))
    res = run_cli(
        "compile-solve", "specs/peg1-benchmark.yaml", "--profile", str(profile), "--out", str(tmp_path / "runs")
    )
    assert res.returncode == 2 and "Traceback" not in res.stderr, res.stderr  # was MPECError's traceback
    assert "backend: 'ampl' needs an AMPL ipopt executable" in res.stderr, res.stderr
    assert not (tmp_path / "runs").exists() or not any((tmp_path / "runs").iterdir())
