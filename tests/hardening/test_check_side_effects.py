"""Issue 9 item 8: `check` keeps run.json in step with certificate.json, writes files with the
umask's modes, refuses an unwritable -o before checking, refuses unknown plan formats and warns
about a non-optimal plan status."""

from __future__ import annotations

import json
import os
import stat
import time

import pytest
from hardening_support import ROOT, run_cli


def _umask(mask: int):
    return lambda: os.umask(mask)


def _mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A real run directory of the cheapest shipped spec (peg 1 benchmark, N = 15), made under umask 022."""
    out = tmp_path_factory.mktemp("runs")
    result = run_cli(
        "compile-solve",
        str(ROOT / "specs/peg1-benchmark.yaml"),
        "--out",
        str(out),
        preexec_fn=_umask(0o022),
        timeout=600,
    )
    assert result.returncode == 0, result.stderr
    (path,) = out.iterdir()
    return path


def _record(run_dir) -> dict:
    return json.loads((run_dir / "run.json").read_text())


def test_run_directory_modes_follow_the_umask(run_dir):
    assert _mode(run_dir) == 0o755
    assert {p.name: _mode(p) for p in run_dir.iterdir()} == dict.fromkeys(
        ["certificate.json", "plan.json", "report-margins.png", "run.json", "spec.yaml"], 0o644
    )


def test_check_rewrites_the_certificate_with_the_umask_mode(run_dir):
    result = run_cli("check", str(run_dir), preexec_fn=_umask(0o027))
    assert result.returncode == 0, result.stderr
    assert _mode(run_dir / "certificate.json") == 0o640


def test_run_json_follows_the_certificate(run_dir, tmp_path):
    plan_file = run_dir / "plan.json"
    original = plan_file.read_text()
    plan = json.loads(original)
    plan["knots"]["theta"][5] += 0.01  # tampered: kinematics and equilibrium no longer hold
    plan_file.write_text(json.dumps(plan))
    try:
        result = run_cli("check", str(run_dir))
        assert result.returncode == 1
        assert json.loads((run_dir / "certificate.json").read_text())["verdict"] == "failed"
        assert _record(run_dir)["verdict"] == "failed" and _record(run_dir)["status"] == "check_failed"
    finally:
        plan_file.write_text(original)
    result = run_cli("check", str(run_dir))
    assert result.returncode == 0
    assert _record(run_dir)["verdict"] == "certified" and _record(run_dir)["status"] == "optimal"


def test_unwritable_output_is_refused_before_the_checks(run_dir, tmp_path):
    start = time.perf_counter()
    result = run_cli("check", str(run_dir), "-o", str(tmp_path / "missing" / "c.json"))
    elapsed = time.perf_counter() - start
    assert result.returncode == 2 and "cannot write the certificate" in result.stderr
    assert "checks of" not in result.stdout  # no check ran
    print(f"unwritable -o refused in {elapsed:.2f} s (whole process)")


def _variant(run_dir, folder, name: str, **fields):
    """A copy of the run's plan.json with top-level `fields` replaced, as `folder/name.json`."""
    plan = json.loads((run_dir / "plan.json").read_text()) | fields
    path = folder / f"{name}.json"
    path.write_text(json.dumps(plan))
    return path


def test_unknown_plan_format_exits_2(run_dir, tmp_path):
    path = _variant(run_dir, tmp_path, "plan2", format="pivotspec-plan/2")
    result = run_cli("check", str(path))
    assert result.returncode == 2 and "format 'pivotspec-plan/2'" in result.stderr, result.stderr


def test_non_optimal_status_is_a_warning(run_dir, tmp_path):
    path = _variant(run_dir, tmp_path, "infeasible", status="infeasible")
    result = run_cli("check", str(path))
    assert result.returncode == 0, result.stderr  # the numbers still check out: certified, with a warning
    assert "warning plan status is 'infeasible', not 'optimal'" in result.stderr
    cert = json.loads((tmp_path / "infeasible.certificate.json").read_text())
    assert cert["verdict"] == "certified" and any("status is 'infeasible'" in w for w in cert["warnings"])
