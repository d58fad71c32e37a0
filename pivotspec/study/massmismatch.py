"""The mass-mismatch study (docs/replay.md): plan with believed masses, replay on the true part.

Every spec is planned in its own process through `pivotspec.planning.run` (complete run directories
are reused); every certified plan is replayed on its target's true part for seeded trials per
cell, a cell being (plan, finger, replay profile, friction error, controller). The mass cells use
the friction error `mu_noise`; plans for the true mass are also replayed at every level of
`friction_levels` (the friction sweep). Each controller of `controls` (open loop, MPC) replays the
same trials: the same seeds. All trials run in one pool of processes.

The record (mass-mismatch.json) holds the configuration, the plans, the cells' counts with their
Wilson intervals, the one-sided Fisher tests of bilevel > benchmark and the verdicts: no wall
time and no absolute path, floats rounded, keys sorted, so the same study writes the same bytes
on any run (the replay speed and the MPC solve times are returned beside it, not in it). MPC
cells are as reproducible as open-loop ones with the study's default latency 0 (the simulation
waits for each solve); with `measured` latency a re-plan takes effect after its wall-clock solve
time, and the MPC cells are not bit-reproducible.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections import defaultdict
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, field
from pathlib import Path

from pivotspec.mechanics import G
from pivotspec.outputfiles import write_text_atomic
from pivotspec.replay import (
    MpcSettings,
    Perturbation,
    load_replay_profile,
    load_run,
    run_specs,
    summarize,
    trial_specs,
    verdict_counts,
)
from pivotspec.replay.fingers import fingers as finger_names
from pivotspec.rundir import is_complete, run_path
from pivotspec.spec import Spec

from .stats import ALPHA, CONFIDENCE, compare, verdict, wilson

STUDY_FILE = "mass-mismatch.json"
FORMAT = "pivotspec-study/2"
#: significant digits of every measured or planned float in the record: far above what the
#: trials resolve, far below the last bits that 1 or 2 BLAS threads may change in a plan
DIGITS = 6
#: a margin at or below this [N] is no margin: the drive is not divided by it
MARGIN_FLOOR = 1e-9
#: the formulations the tests compare (robustness.uncertainty)
BILEVEL, BENCHMARK = "mass", "none"


@dataclass(frozen=True)
class Target:
    """One true part and the specs planned for it: `name` labels it (gear1, or a spec file's
    stem), `true_mass` [kg] is the simulated part's, `trials` per mass cell."""

    name: str
    true_mass: float
    specs: tuple[Spec, ...]
    trials: int


@dataclass(frozen=True)
class StudyConfig:
    """How every target is replayed: seeds, fingers, profiles, the friction errors and force noise."""

    seed: int = 0
    fingers: tuple[str, ...] = field(default_factory=finger_names)  # every registered finger
    profiles: tuple[str, ...] = ("default", "stiff")
    mu_noise: float = 0.1  # relative friction error (std) of the mass cells
    friction_levels: tuple[float, ...] = (0.0, 0.1, 0.2, 0.3)  # the friction sweep, plans for the true mass
    friction_trials: int = 10  # per friction-sweep cell
    force_noise: float = 0.05  # N per axis (std)
    controls: tuple[str, ...] = ("open",)  # the controllers that replay every cell's trials (replay.mpc.CONTROLS)
    # how the mpc control re-plans (latency 0: a reproducible record)
    mpc: MpcSettings = field(default_factory=lambda: MpcSettings(latency="0"))

    def control(self, name: str) -> MpcSettings | None:
        """The replay's control settings for the controller `name` (None: open loop)."""
        return self.mpc if name == "mpc" else None

    def perturbation(self, true_mass: float, mu_noise: float) -> Perturbation:
        """The true part a plan is replayed on (ValueError for a mass or noise no part has)."""
        return Perturbation(mass=true_mass, mu_noise=mu_noise, force_noise=self.force_noise)

    def sweep_levels(self) -> list[float]:
        """The friction sweep's levels beyond the mass cells' own (which it shares), ascending."""
        return sorted({mu for mu in self.friction_levels if mu != self.mu_noise})


def rounded(x: float | None, digits: int = DIGITS) -> float | None:
    """`x` to `digits` significant digits (None and non-finite values stay None; -0 is 0)."""
    if x is None or not math.isfinite(x):
        return None
    return float(f"{x:.{digits}g}") + 0.0


def _solve(spec: Spec, out: Path) -> str:
    """Compile, solve and check one spec in this process; the run directory's path."""
    from pivotspec.planning import run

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


def family(spec: dict) -> str:
    """`exec` for a spec with any execution limit (docs/execution.md), else `paper`."""
    limits = spec.get("task", {}).get("execution") or {}
    return "exec" if any(v is not None for v in limits.values()) else "paper"


def pairing_key(spec: dict) -> str:
    """What the plans that are compared share, as 10 hex digits: the hash of the resolved spec
    without its name, description, mass and formulation (so a benchmark and a bilevel plan at one
    mass that pair differ in nothing else)."""
    rest = json.loads(json.dumps(spec))
    for key in ("name", "description"):
        rest.pop(key, None)
    rest.get("object", {}).pop("mass", None)
    rest.get("robustness", {}).pop("uncertainty", None)
    return hashlib.sha256(json.dumps(rest, sort_keys=True).encode()).hexdigest()[:10]


def mass_margin(worst: dict) -> float | None:
    """The plan's worst margin of the studied kind [N]: min(eps+*, eps-*); None when either is
    unknown or the minimum is no margin (<= MARGIN_FLOOR)."""
    values = [v for k in ("eps_plus", "eps_minus") if k in worst and (v := worst[k].value) is not None]
    if len(values) < 2 or min(values) <= MARGIN_FLOOR:  # either unknown, or no margin
        return None
    return min(values)


def plan_row(run, target: Target) -> dict:
    """What characterises a plan: its target, family, planned mass [kg], formulation, cone use, worst
    eps margins [N], and the eps the true part needs [N] (positive: the true part is lighter,
    model.md 1.6 item 5); `run` is the run directory's name (the record holds no absolute path)."""
    plan = run.plan
    mass = plan.spec["object"]["mass"]
    worst = plan.margins.worst
    uncertainty = plan.spec["robustness"]["uncertainty"]
    return {
        "plan": plan.spec["name"],
        "run": run.path.name,
        "object": target.name,
        "family": family(plan.spec),
        "pairing": pairing_key(plan.spec),
        "certificate": run.verdict,
        "planned_mass": rounded(mass),
        "uncertainty": uncertainty,
        "formulation": "benchmark" if uncertainty == BENCHMARK else f"bilevel-{uncertainty}",
        "cone_usage": rounded(cone_usage(plan)),
        "eps_plus": rounded(worst["eps_plus"].value),
        "eps_minus": rounded(worst["eps_minus"].value),
        "mass_margin": rounded(mass_margin(worst)),
        "eps_needed": rounded((target.true_mass - mass) * G),  # -(extra weight): < 0 needs eps- >= |eps|
        "for_true_mass": math.isclose(mass, target.true_mass, rel_tol=1e-9),
    }


def outcome(trial: dict) -> dict:
    """The part of a trial record the study keeps: its seed and verdicts (no wall time)."""
    return {
        "seed": trial["seed"],
        "pivoted": trial["pivoted"],
        "as_planned": trial["as_planned"],
        "misses": list(trial["misses"]),
        "reason": trial["reason"],
        "drive_rms": rounded(trial["drive"]["rms"]),
    }


def summarize_cell(trials: list[dict], margin: float | None) -> dict:
    """A cell's counts with their Wilson intervals, the controller's successes (pivoted but not as
    planned), reasons and misses, and the drive: median of the trials' drive.rms [N] and that over
    the plan's mass margin `margin` [N] (None without a margin)."""
    counts = verdict_counts(trials)
    n, pivoted, as_planned, drive = (
        counts["trials"],
        counts["pivoted"],
        counts["as_planned"],
        counts["drive_rms_median"],
    )
    return {
        **counts,
        "pivoted_ci": [rounded(x) for x in wilson(pivoted, n)],
        "as_planned_ci": [rounded(x) for x in wilson(as_planned, n)],
        "controller_successes": pivoted - as_planned,
        "drive_rms_median": rounded(drive),
        "drive_per_margin": None if drive is None or margin is None else rounded(drive / margin),
        "outcomes": [outcome(t) for t in trials],
    }


def replan_counts(trials: list[dict]) -> dict:
    """An MPC cell's re-plans: how many ran, failed and overran, over its trials (no solve time:
    the record holds no wall time)."""
    entries = [e for t in trials for e in t["mpc"]["replans"]]
    return {
        "replans": len(entries),
        **{f"replans_{k}": sum(e["outcome"] == k for e in entries) for k in ("failed", "overrun")},
    }


def cell_plan(plans: list[dict], owners: list[Target], cfg: StudyConfig) -> list[tuple[int, str, str, float, int]]:
    """Every cell to replay: (plan index, finger, profile, friction error, trials), `owners[i]` the
    target of plan i; uncertified plans are reported, not replayed; the friction sweep replays the
    plans for the true mass only."""
    cells = []
    for i, (row, target) in enumerate(zip(plans, owners)):
        if row["certificate"] != "certified":
            continue
        levels = [(cfg.mu_noise, target.trials)]
        if row["for_true_mass"]:
            levels += [(mu, cfg.friction_trials) for mu in cfg.sweep_levels()]
        cells += [(i, f, p, mu, n) for f in cfg.fingers for p in cfg.profiles for mu, n in levels]
    return cells


def replay_cells(
    cells, runs, owners: list[Target], cfg: StudyConfig, workers: int
) -> tuple[list[list[dict]], dict | None]:
    """The trial records of every cell (plan index, finger, profile, friction error, trials,
    controller; one pool for all; `runs[i]`, `owners[i]` plan i's run and target) and the replay
    speed (summarize's figures, with the MPC solve times)."""
    batch, cell_of = [], []
    for c, (i, finger, profile, mu, n, control) in enumerate(cells):
        pert = cfg.perturbation(owners[i].true_mass, mu)
        specs = trial_specs(
            runs[i], n, cfg.seed, finger, load_replay_profile(profile), pert, control=cfg.control(control)
        )
        batch += specs
        cell_of += [c] * len(specs)
    results, wall = run_specs(batch, workers) if batch else ([], 0.0)
    grouped: list[list[dict]] = [[] for _ in cells]
    for c, result in zip(cell_of, results):
        grouped[c].append(result)
    return grouped, summarize(results, wall, workers) if results else None


def _control(cell: dict) -> dict:
    """A cell's controller as tests and verdicts name it: {} for open loop (the record before MPC
    had no controller), else {"control": name}."""
    control = cell.get("control", "open")
    return {} if control == "open" else {"control": control}


def comparisons(plans: list[dict], cells: list[dict]) -> list[dict]:
    """The one-sided Fisher test of bilevel > benchmark per configuration (object, family, finger,
    profile, friction error, controller) and planned mass, where both plans were replayed; an
    untested configuration's mass says why. Plans pair only when nothing but mass and formulation differ."""
    by_config: dict[tuple, dict[tuple, dict[str, dict]]] = defaultdict(lambda: defaultdict(dict))
    for cell in cells:
        row = plans[cell["plan"]]
        config = (
            row["object"],
            row["family"],
            cell["finger"],
            cell["profile"],
            cell["mu_noise"],
            tuple(_control(cell).items()),
        )
        by_config[config][(row["pairing"], row["planned_mass"])][row["uncertainty"]] = cell
    tests = []
    for (obj, fam, finger, profile, mu, control), pairs in by_config.items():
        for (_, mass), arms in pairs.items():
            test = {
                "object": obj,
                "family": fam,
                "finger": finger,
                "profile": profile,
                "mu_noise": mu,
                **dict(control),
                "planned_mass": mass,
            }
            if BILEVEL in arms and BENCHMARK in arms:
                counts = {
                    name: (arms[u]["pivoted"], arms[u]["trials"])
                    for name, u in (("bilevel", BILEVEL), ("benchmark", BENCHMARK))
                }
                c = compare(mass, counts["bilevel"], counts["benchmark"])
                test |= {
                    "bilevel": list(c.bilevel),
                    "benchmark": list(c.benchmark),
                    "p_value": c.p_value,
                    "significant": c.significant,
                }
            else:
                missing = "benchmark" if BENCHMARK not in arms else "bilevel-mass"
                test |= {"untested": f"no replayed {missing} plan"}
            tests.append(test)
    return tests


def verdicts(tests: list[dict]) -> list[dict]:
    """One verdict line per configuration, in the order of its first test, from its tests at ALPHA."""
    by_config: dict[tuple, list[dict]] = defaultdict(list)
    for t in tests:
        by_config[
            (t["object"], t["family"], t["finger"], t["profile"], t["mu_noise"], tuple(_control(t).items()))
        ].append(t)
    lines = []
    for (obj, fam, finger, profile, mu, control), group in by_config.items():
        done = [compare(t["planned_mass"], tuple(t["bilevel"]), tuple(t["benchmark"])) for t in group if "p_value" in t]
        untested = [f"{1e3 * t['planned_mass']:g} g ({t['untested']})" for t in group if "untested" in t]
        label = " ".join([obj, fam, finger, profile, *dict(control).values(), f"mu error {mu:g}"])
        lines.append(
            {
                "object": obj,
                "family": fam,
                "finger": finger,
                "profile": profile,
                "mu_noise": mu,
                **dict(control),
                "line": verdict(label, done, untested),
            }
        )
    return lines


def build_record(plans: list[dict], cells: list[dict], cfg: StudyConfig, targets: list[Target]) -> dict:
    """The study record: configuration, plans, cells, tests and verdicts (no wall time, no paths)."""
    tests = comparisons(plans, cells)
    config = asdict(cfg) | {
        "alpha": ALPHA,
        "confidence": CONFIDENCE,
        "targets": [
            {"name": t.name, "true_mass": t.true_mass, "trials": t.trials, "plans": [s.name for s in t.specs]}
            for t in targets
        ],
    }
    return {
        "format": FORMAT,
        "config": config,
        "plans": plans,
        "cells": cells,
        "tests": tests,
        "verdicts": verdicts(tests),
    }


def record_text(record: dict) -> str:
    """The record as written: sorted keys, so equal records are equal bytes."""
    return json.dumps(record, indent=1, sort_keys=True) + "\n"


def run_study(targets: list[Target], out: Path, cfg: StudyConfig, workers: int) -> tuple[dict, dict | None]:
    """Plan, replay and test; the study record (also written to out/mass-mismatch.json) and the
    replay speed (summarize's figures of all trials; None when nothing was replayed)."""
    owners = [t for t in targets for _ in t.specs]
    paths = plan_all([s for t in targets for s in t.specs], out, workers)
    runs = [load_run(p) for p in paths]
    plans = [plan_row(run, target) for run, target in zip(runs, owners)]
    todo = [(*cell, control) for cell in cell_plan(plans, owners, cfg) for control in cfg.controls]
    trials, speed = replay_cells(todo, runs, owners, cfg, workers)
    cells = [
        {"plan": i, "finger": f, "profile": p, "mu_noise": mu, "control": control}
        | summarize_cell(res, plans[i]["mass_margin"])
        | (replan_counts(res) if control == "mpc" else {})
        for (i, f, p, mu, _, control), res in zip(todo, trials)
    ]
    record = build_record(plans, cells, cfg, targets)
    out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out / STUDY_FILE, record_text(record))
    return record, speed


__all__ = [
    "BENCHMARK",
    "BILEVEL",
    "DIGITS",
    "FORMAT",
    "STUDY_FILE",
    "StudyConfig",
    "Target",
    "build_record",
    "cell_plan",
    "comparisons",
    "cone_usage",
    "family",
    "mass_margin",
    "outcome",
    "pairing_key",
    "plan_all",
    "plan_row",
    "record_text",
    "replan_counts",
    "rounded",
    "run_study",
    "summarize_cell",
    "verdicts",
]
