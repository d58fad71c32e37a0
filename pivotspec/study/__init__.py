"""The mass-mismatch study (docs/replay.md): plan with believed masses, replay on the true part.

Plans every spec it is given (sweeps expanded; shipped default: specs/sweeps/gear1-mass-mismatch.yaml,
gear 1 at 100/110/140/170 g, benchmark and bilevel-mass), each in its own process through
`pivotspec.api.run` (run directories are reused when complete), then replays every certified
plan on the true part for N seeded trials per (finger, replay profile), with friction error and
force noise, all trials in one pool of processes. Further spec lists (execution-limited plans)
are added by passing their files.
"""

from __future__ import annotations

import json
import math
from collections import defaultdict
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path

from pivotspec.mechanics import G
from pivotspec.outputfiles import write_text_atomic
from pivotspec.replay import Perturbation, load_replay_profile, load_run, run_specs, summarize, trial_specs
from pivotspec.rundir import is_complete, run_path
from pivotspec.spec import Spec

STUDY_FILE = "mass-mismatch.json"


@dataclass(frozen=True)
class StudyConfig:
    """What the study replays: the true mass [kg], trials, seeds, fingers, profiles and the noise."""

    true_mass: float = 0.14
    trials: int = 10
    seed: int = 0
    fingers: tuple[str, ...] = ("floating", "iiwa")
    profiles: tuple[str, ...] = ("soft", "default", "stiff")
    mu_noise: float = 0.1  # relative friction error (std) per pair and trial
    force_noise: float = 0.05  # N per axis (std)

    @property
    def perturbation(self) -> Perturbation:
        """The true part every plan is replayed on (ValueError for a mass or noise no part has)."""
        return Perturbation(mass=self.true_mass, mu_noise=self.mu_noise, force_noise=self.force_noise)


def _solve(spec: Spec, out: Path) -> str:
    """Compile, solve and check one spec in this process; the run directory's path."""
    from pivotspec.api import run

    return str(run(spec, out=out).path)


def plan_all(specs: list[Spec], out: Path, workers: int) -> list[Path]:
    """The run directory of every spec, solving those not yet complete (in parallel processes)."""
    paths = [run_path(s, s.solver, out) for s in specs]
    todo = [(s, p) for s, p in zip(specs, paths) if not is_complete(p)]
    if todo:
        with ProcessPoolExecutor(max_workers=max(1, min(workers, len(todo)))) as pool:
            list(pool.map(_solve, [s for s, _ in todo], [out] * len(todo)))
    return paths


def cone_usage(plan) -> float:
    """Largest finger-cone use of a plan over its knots: max |f_tP| / (mu_P f_nP) (1 = at the limit)."""
    mu_P = plan.spec["contacts"]["finger"]["mu"]
    k = plan.knots
    return max(abs(t) / (mu_P * n) for t, n in zip(k.f_tP, k.f_nP) if n > 1e-9)


def plan_row(run, true_mass: float) -> dict:
    """What characterises a plan: planned mass, formulation, cone use, worst eps margins, and the
    eps the true part needs (positive: the true part is lighter, model.md 1.6 item 5)."""
    plan = run.plan
    mass = plan.spec["object"]["mass"]
    worst = plan.margins.worst
    return {
        "plan": plan.spec["name"],
        "run_dir": str(run.path),
        "certificate": run.verdict,
        "planned_mass": mass,
        "formulation": "benchmark" if plan.spec["robustness"]["uncertainty"] == "none" else f"bilevel-{plan.spec['robustness']['uncertainty']}",
        "cone_usage": cone_usage(plan),
        "eps_plus": worst["eps_plus"].value,
        "eps_minus": worst["eps_minus"].value,
        "eps_needed": (true_mass - mass) * G,  # -(extra weight) [N]: < 0 needs eps- >= |eps|
    }


def run_study(specs: list[Spec], out: Path, cfg: StudyConfig, workers: int) -> dict:
    """Plan, replay and summarise; returns the study record (also written to out/mass-mismatch.json)."""
    paths = plan_all(specs, out, workers)
    pert = cfg.perturbation
    rows, batch, owners = [], [], []
    for path in paths:
        run = load_run(path)
        row = plan_row(run, cfg.true_mass)
        rows.append(row)
        if run.verdict != "certified":
            continue  # an uncertified plan is reported, not replayed
        for finger in cfg.fingers:
            for name in cfg.profiles:
                specs_ = trial_specs(run, cfg.trials, cfg.seed, finger, load_replay_profile(name), pert)
                batch += specs_
                owners += [(len(rows) - 1, finger, name)] * len(specs_)
    results, wall = run_specs(batch, workers)
    grouped: dict[tuple, list[dict]] = defaultdict(list)
    for owner, result in zip(owners, results):
        grouped[owner].append(result)
    for (i, finger, name), res in grouped.items():
        rows[i].setdefault("replays", {})[f"{finger}/{name}"] = {"summary": summarize(res, sum(r["wall_time"] for r in res), 1),
                                                                 "trials": res}
    record = {"format": "pivotspec-study/1", "config": asdict(cfg), "rows": rows,
              "speed": summarize(results, wall, workers) if results else None}
    out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out / STUDY_FILE, json.dumps(record, indent=1))
    return record


def success_cells(row: dict, cfg: StudyConfig) -> list[str]:
    """`k/N` per (finger, profile) column of one row, `-` when the plan was not replayed."""
    cells = []
    for finger in cfg.fingers:
        for name in cfg.profiles:
            rep = row.get("replays", {}).get(f"{finger}/{name}")
            cells.append("-" if rep is None else f"{rep['summary']['successes']}/{rep['summary']['trials']}")
    return cells


def main_reasons(row: dict) -> str:
    """The failure reasons of all replays of a row, most frequent first."""
    counts: dict[str, int] = defaultdict(int)
    for rep in row.get("replays", {}).values():
        for reason, n in rep["summary"]["reasons"].items():
            counts[reason] += n
    return ", ".join(f"{k} {v}" for k, v in sorted(counts.items(), key=lambda kv: -kv[1]))


def fmt(value: float | None, digits: int = 3) -> str:
    return "null" if value is None or (isinstance(value, float) and math.isnan(value)) else f"{value:.{digits}g}"


__all__ = ["STUDY_FILE", "StudyConfig", "cone_usage", "fmt", "main_reasons", "plan_all", "plan_row", "run_study",
           "success_cells"]
