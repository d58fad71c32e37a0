"""Sweeps that re-solve (pivotspec/batch/resolve.py, issue 27 part 4): a sweep in one solver process
compiles its NLP once and re-solves it per variant (warm from the previous one); each plan is
certified and the variant's fresh compile-solve (per knot, 1e-6; not yet for the benchmark:
marked); another structure gets its own Planner; what a Planner cannot express falls back to
today's path and says why; `pivotspec batch` records how each variant was solved and still resumes.

Real solves of peg 1 (horizon 15): a few seconds each on 2 cores.
"""

from __future__ import annotations

import json
import shutil
import sys

import pytest
from batch_support import ROOT, SPECS, batch, complete_runs, leftovers, summary

from pivotspec.api import solve_spec
from pivotspec.batch import load_variants, resolve
from pivotspec.model import Plan

sys.path.insert(0, str(ROOT / "tests" / "compile"))
from canonical_support import moved, plan_arrays

MASSES = "[40 g, 45 g, 50 g]"
FINGER = "[0.8, 0.85, 0.9]"  # mu_P
# a benchmark plan has no selection stage (its optimal set is not one point) and a Planner's NLP holds
# the start state by bounds, so its benchmark plans are off their fresh compile-solves by about the
# 1e-6 scale, even at the data it was compiled with (peg 1 at 40 g: 0.96; gear 1 at 130 g: 1.9)
OFF_FRESH = "a Planner's benchmark plan is not yet its fresh compile-solve to 1e-6 (issue 27)"


def _sweep(folder, name: str, base: str, sweep: str, extra: str = ""):
    """A sweep of the shipped spec `base` written as a spec file in `folder`."""
    path = folder / f"{name}.yaml"
    path.write_text(f"pivotspec: 1\nextends: {SPECS / base}\nname: {name}\n{extra}sweep:\n{sweep}")
    return path


def _records(out) -> dict[str, dict]:
    """run.json of every complete run under `out`, by the spec's name."""
    return {
        json.loads((d / "plan.json").read_text())["spec"]["name"]: json.loads((d / "run.json").read_text())
        for d in complete_runs(out)
    }


@pytest.fixture(autouse=True)
def no_planners():
    """Each test starts with no Planner kept in this process (the cache is the process's)."""
    resolve._planners.clear()
    yield
    resolve._planners.clear()


@pytest.fixture(scope="module")
def mass_sweep(tmp_path_factory):
    return _sweep(tmp_path_factory.mktemp("sweep"), "peg1-resolve", "peg1-benchmark.yaml", f"  object.mass: {MASSES}\n")


def _one_process(sweep, out):
    """The variants of `sweep` run one by one in this process, as a batch solver process runs them:
    (variants, the Planner's builds after the first variant, the Planners kept at the end)."""
    resolve._planners.clear()
    variants, _ = load_variants([sweep])
    resolve.run_variant(variants[0].spec, variants[0].profile, out)
    (kept,) = resolve._planners.values()
    builds = kept.planner.builds
    for v in variants[1:]:
        resolve.run_variant(v.spec, v.profile, out)
    return variants, builds, [k.planner for k in resolve._planners.values()]


def _same_as_fresh(variants, out) -> None:
    """Every written plan is its variant's fresh compile-solve, per knot, to 1e-6 of each quantity's scale."""
    for v in variants:
        written = Plan.model_validate_json((out / v.key / "plan.json").read_text())
        gaps = moved(plan_arrays(written), plan_arrays(solve_spec(v.spec, v.profile).plan))
        assert max(gaps.values()) <= 1.0, (v.name, gaps)


@pytest.mark.parametrize(("base", "field", "values", "stages"), [
    ("peg1-benchmark.yaml", "object.mass", MASSES, 1),
    ("peg1-bilevel-mass.yaml", "contacts.finger.mu", FINGER, 2),  # the bilevel stage and the selection
    ("peg1-bilevel-mass.yaml", "object.mass", MASSES, 2),  # the margins' scale |m g| changes: the Planner rescales
], ids=["benchmark mass", "mass-robust finger friction", "mass-robust mass"])  # fmt: skip
def test_a_sweep_compiles_once_and_every_plan_is_certified(tmp_path, base, field, values, stages):
    out = tmp_path / "runs"
    variants, builds, kept = _one_process(_sweep(tmp_path, "peg1-resolve", base, f"  {field}: {values}\n"), out)
    assert len(variants) == 3 and builds == stages
    assert len(kept) == 1 and kept[0].builds == builds  # no NLP built after the first variant
    records = _records(out)
    assert [records[v.name]["planner"] for v in variants] == [resolve.COMPILED, resolve.REUSED, resolve.REUSED]
    for v in variants:
        assert (records[v.name]["status"], records[v.name]["verdict"]) == ("optimal", "certified"), records[v.name]
    if stages == 2:
        _same_as_fresh(variants, out)


@pytest.mark.xfail(strict=True, reason=OFF_FRESH)
def test_a_benchmark_mass_sweep_re_solves_to_its_fresh_plans(mass_sweep, tmp_path):
    variants, _, _ = _one_process(mass_sweep, tmp_path)
    _same_as_fresh(variants, tmp_path)


def test_another_structure_gets_its_own_planner_and_what_a_planner_cannot_do_falls_back(tmp_path):
    mixed = _sweep(
        tmp_path, "peg1-mixed", "peg1-bilevel-mass.yaml", "  contacts.finger.mu: [0.8, 0.9]\n  task.horizon: [15, 16]\n"
    )
    masses = _sweep(tmp_path, "peg1-masses", "peg1-bilevel-mass.yaml", "  object.mass: [40 g, 50 g]\n")
    paper = _sweep(tmp_path, "peg1-paper", "peg1-bilevel-mass.yaml", "  object.mass: [40 g]\n", extra="solver: paper\n")
    variants, _ = load_variants([mixed, masses, paper])
    out = tmp_path / "runs"
    for v in variants:
        resolve.run_variant(v.spec, v.profile, out)
    records = _records(out)
    how = {v.name: (records[v.name]["planner"], records[v.name]["planner_reason"]) for v in variants}
    horizon = {v.name: v.spec.task.horizon for v in variants}
    mixed_names = [v.name for v in variants if v.source == mixed]
    for n in (15, 16):  # each horizon compiles its own Planner once, then re-solves it
        assert sorted(how[name][0] for name in mixed_names if horizon[name] == n) == [
            resolve.COMPILED,
            resolve.REUSED,
        ], how
    # the horizon-15 Planner was compiled at 45 g: other masses re-solve on it, rescaled to |m g|
    for name in (v.name for v in variants if v.source == masses):
        assert how[name] == (resolve.REUSED, ""), how
    (fell,) = [v.name for v in variants if v.source == paper]
    assert how[fell][0] == resolve.FALLBACK and "benchmark plan" in how[fell][1], how
    assert all(r["verdict"] == "certified" for r in records.values()), records


def test_the_batch_records_the_planner_and_resumes(tmp_path):
    sweep = _sweep(tmp_path, "peg1-finger", "peg1-bilevel-mass.yaml", f"  contacts.finger.mu: {FINGER}\n")
    out = tmp_path / "batch"
    first = batch(sweep, "--workers", 1, "--out", out)
    assert first.returncode == 0, first.stdout + first.stderr
    rows = summary(out)[1]["rows"]
    assert [r["planner"] for r in rows] == [resolve.COMPILED, resolve.REUSED, resolve.REUSED]
    shutil.rmtree(out / rows[1]["run"])  # as if the batch had stopped before this variant was written
    again = batch(sweep, "--workers", 1, "--out", out)
    assert again.returncode == 0, again.stdout + again.stderr
    rows = summary(out)[1]["rows"]
    assert [r["reused"] for r in rows] == [True, False, True]  # only the lost run is solved again
    assert [r["planner"] for r in rows] == [
        resolve.COMPILED,
        resolve.COMPILED,
        resolve.REUSED,
    ]  # its new worker compiles anew
    assert all(r["verdict"] == "certified" for r in rows) and leftovers(out) == []


def test_a_re_solve_is_warm_only_across_a_small_step_of_the_data():
    # warm from 110 g, gear 1 at 170 g landed on another optimum that failed its check (resolve.WARM_STEP)
    kept = resolve.Kept(planner=None, last="the last solve", data={"mg": 1.0, "mu_A": 0.3})
    assert kept.warm_for({"mg": 1.0 + resolve.WARM_STEP / 2, "mu_A": 0.3}) == "the last solve"
    assert kept.warm_for({"mg": 1.0, "mu_A": 0.3 * (1 + 2 * resolve.WARM_STEP)}) is None
    assert kept.warm_for({"mg": 1.0}) is None  # other data: another structure's
    assert resolve.Kept(planner=None).warm_for({"mg": 1.0}) is None  # nothing solved yet
