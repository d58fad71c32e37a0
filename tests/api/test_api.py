"""The public Python API (`import pivotspec as ps`, docs/python-api.md): real solves, checks,
replays, a report and a batch of small shipped specs, read back from the files they write."""

from __future__ import annotations

import json
import os
import sys
import types
from pathlib import Path

import pytest

import pivotspec as ps
from pivotspec.model import Plan

ROOT = Path(__file__).resolve().parents[2]
PEG1 = ROOT / "specs" / "peg1-bilevel-mass.yaml"


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> ps.Run:
    """peg 1 planned for 40 g (the file says 45 g) through the API, written under a temporary folder."""
    spec = ps.load_spec(PEG1)
    spec.object.mass = 0.04
    return ps.solve(spec, out=tmp_path_factory.mktemp("runs"))


def test_every_public_name_resolves_and_is_listed():
    assert set(ps.__all__) == set(ps._LAZY) | {"__version__"}
    for name in ps.__all__:
        assert not isinstance(getattr(ps, name), types.ModuleType), name


def test_the_functions_survive_imports_of_their_namesake_subpackages():
    # importing pivotspec.check binds the subpackage on its parent: the API's function must stay
    import pivotspec.batch
    import pivotspec.check
    import pivotspec.replay
    import pivotspec.report  # noqa: F401
    from pivotspec import api
    from pivotspec.check import certify_plan

    assert (ps.check, ps.replay, ps.batch, ps.report) == (api.check, api.replay, api.batch, api.report)
    assert certify_plan is sys.modules["pivotspec.check"].certify_plan


def test_solve_writes_the_run_it_returns(run):
    assert run.certified and run.status == run.solve_status == "optimal" and run.path is not None
    on_disk = Plan.model_validate_json((run.path / "plan.json").read_text())
    assert on_disk.digest() == run.plan.digest()
    assert run.margins == {f: w.value for f, w in on_disk.margins.worst.items()} and run.margins["eps_plus"] > 0
    assert ps.load_spec(run.path / "spec.yaml").object.mass == 0.04  # the edit, not the file's 45 g
    assert json.loads((run.path / "run.json").read_text())["verdict"] == run.certificate.verdict == "certified"


def test_check_reads_a_run_a_plan_a_folder_and_a_file_alike(run):
    certificates = [ps.check(t) for t in (run, run.plan, run.path / "plan.json")]
    assert {c.verdict for c in certificates} == {"certified"}
    assert [c.checks for c in certificates[1:]] == [certificates[0].checks] * 2
    assert [(c.name, c.value) for c in certificates[0].checks] == [(c.name, c.value) for c in run.certificate.checks]


def test_check_of_a_file_that_is_no_plan_raises_plan_input_error(tmp_path):
    (tmp_path / "plan.json").write_text("{not json")
    with pytest.raises(ps.PlanInputError):
        ps.check(tmp_path)


def test_a_failed_solve_raises_with_its_status_and_is_written_as_failed(tmp_path):
    with pytest.raises(ps.SolveFailed) as failed:
        ps.solve(ROOT / "specs" / "peg2-benchmark.yaml", out=tmp_path, time_limit=1e-3)
    exc = failed.value
    assert exc.status == "time_limit" and "solve failed: status time_limit" in str(exc)
    assert json.loads((exc.run.path / "run.json").read_text())["status"] == "time_limit"


def test_bad_input_is_a_clear_error(tmp_path):
    with pytest.raises(ValueError, match="has a sweep"):
        ps.solve(ROOT / "specs" / "sweeps" / "gear1-mass-mismatch.yaml", write=False)
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"pivotspec: 1\nextends: {PEG1}\nname: bad\nobject: {{mass: -3 g}}\n")
    with pytest.raises(ps.SpecError) as error:
        ps.load_spec(bad)
    assert any(issue.position is not None and issue.position.line == 4 for issue in error.value.issues), str(
        error.value
    )


def test_replay_in_memory_and_into_the_run_directory(run):
    with pytest.raises(ps.ReplayInputError, match="not certified"):
        ps.replay(run.plan)  # a bare Plan carries no certificate
    in_memory = ps.replay(run.plan, force=True, frames=0)
    assert in_memory.path is None and not (run.path / "trials.json").exists()
    written = ps.replay(run, trials=2, frames=0)
    assert written.path == run.path / "trials.json"
    records = json.loads(written.path.read_text())["trials"]
    assert [(t.seed, t.pivoted, t.as_planned, t.reason) for t in written.trials] == [
        (r["seed"], r["pivoted"], r["as_planned"], r["reason"]) for r in records
    ]
    assert written.pivoted == sum(r["pivoted"] for r in records) == written.summary["pivoted"]
    # a trial depends on its seed only: seed 0 in memory is seed 0 written
    assert in_memory.trials[0].record["theta_max_deg"] == written.trials[0].record["theta_max_deg"]


def test_replay_refuses_a_failed_or_broken_plan_in_memory(run):
    failed = run.plan.model_copy(update={"status": "infeasible"})
    with pytest.raises(ps.ReplayInputError, match="did not succeed"):
        ps.replay(failed, force=True)
    broken = run.plan.model_copy(deep=True)
    broken.knots.theta.pop()  # one knot short of its spec's horizon: the reader's check, not a simulator's IndexError
    with pytest.raises(ps.ReplayInputError, match="not a pivotspec plan: knots.theta"):
        ps.replay(broken, force=True)


def test_report_draws_the_run_from_its_files(run):
    report = ps.report(run)
    assert report.kind == "run" and report.figures
    assert all(p.is_file() and p.parent == run.path for p in [*report.figures, report.markdown, report.html])


def test_batch_returns_the_rows_of_its_summary(tmp_path):
    environ = dict(os.environ)
    result = ps.batch([ROOT / "specs" / "peg2-benchmark.yaml"], out=tmp_path, workers=1)
    assert dict(os.environ) == environ  # the workers' thread limits stay theirs (Dask's nanny sets them here)
    (row,) = result.rows
    assert result.ok and row["name"] == "peg2-benchmark" and row["verdict"] == "certified"
    plan = Plan.model_validate_json((result.folder / row["run"] / "plan.json").read_text())
    assert row["eps_plus [N]"] == pytest.approx(plan.margins.worst["eps_plus"].value, rel=1e-12)
    assert json.loads((tmp_path / "summary.json").read_text())["rows"][0]["run"] == row["run"]


def test_batch_refuses_a_bad_spec_before_running_anything(tmp_path):
    with pytest.raises(ps.BatchInputError):
        ps.batch([tmp_path / "missing.yaml"], out=tmp_path / "out")
    assert not (tmp_path / "out").exists()
