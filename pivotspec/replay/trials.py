"""Seeded replay trials of a run directory's plan, in parallel processes; `trials.json`.

Trial i uses seed `seed + i` (rerun it alone with `--seed seed+i --trials 1`). Workers are
separate processes, each trial a fresh PyBullet connection, so results do not depend on which
worker ran a trial or in which order.
"""

from __future__ import annotations

import json
import math
import statistics
import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import overload

from pivotspec.inputfiles import InputFileError, read_json_bounded
from pivotspec.model import (
    CERTIFICATE_FILE,
    MAX_PLAN_BYTES,
    PLAN_FILE,
    Plan,
    PlanInputError,
    Problem,
    plan_problem,
    read_plan,
)
from pivotspec.outputfiles import write_text_atomic

from .mpc import MpcSettings, control_config, replan_summary
from .profiles import ReplayProfile
from .store import write_trial_files
from .trial import Perturbation, TrialSpec, run_trial

TRIALS_FILE = "trials.json"
TRIALS_FORMAT = "pivotspec-trials/2"  # /2: the verdicts pivoted and as_planned replace success
FRAMES = 6  # rendered frames per trial by default (`pivotspec replay --frames`); about 4 % of a trial's time
MAX_FRAMES = 60  # at most: each costs about 0.7 % of a trial, and the report lays them out as one filmstrip


class ReplayInputError(ValueError):
    """Bad input to a replay (exit code 2): what is wrong, and where."""


@dataclass(frozen=True)
class RunPlan:
    """A run directory's plan (JSON text, parsed), the Problem it solves (`model.plan_problem`) and
    its certificate verdict (None: no certificate)."""

    path: Path
    plan_json: str
    plan: Plan
    problem: Problem
    verdict: str | None


def load_run(run_dir: Path) -> RunPlan:
    """Read `plan.json` and `certificate.json` of a run directory; ReplayInputError if unusable."""
    plan_file = run_dir / PLAN_FILE
    if not run_dir.is_dir():
        raise ReplayInputError(f"{run_dir}: not a run directory (expected a folder holding plan.json)")
    try:  # bounded, typed and fitted to its spec as `pivotspec check` reads it: a FIFO is an error, not a hang
        plan = read_plan(plan_file)
        prob = plan_problem(plan, str(plan_file))
    except PlanInputError as exc:
        more = f" (and {len(exc.problems) - 1} more)" if len(exc.problems) > 1 else ""
        raise ReplayInputError(f"{plan_file}: not a pivotspec plan: {exc.problems[0]}{more}") from None
    if plan.status != "optimal":
        raise ReplayInputError(f"{plan_file}: the solve did not succeed (status {plan.status!r}); nothing to replay")
    return RunPlan(run_dir, plan.model_dump_json(), plan, prob, _verdict(run_dir / CERTIFICATE_FILE, plan))


def _verdict(cert: Path, plan: Plan) -> str | None:
    """The certificate's verdict on `plan` (None: no certificate.json); one made for another plan
    (plan.json edited since, a certificate without its plan's digest) is `stale`, not `certified`."""
    if not cert.exists():
        return None
    try:
        data = read_json_bounded(cert, MAX_PLAN_BYTES, CERTIFICATE_FILE)
        verdict, digest = data.get("verdict"), data.get("plan_digest")
    except (InputFileError, AttributeError) as exc:
        raise ReplayInputError(f"{cert}: cannot read the certificate: {exc}") from None
    return verdict if digest == plan.digest() else f"stale: {CERTIFICATE_FILE} was made for another {PLAN_FILE}"


@overload
def record_path(record: Path, seed: int, n: int) -> str: ...
@overload
def record_path(record: None, seed: int, n: int) -> None: ...
def record_path(record: Path | None, seed: int, n: int) -> str | None:
    """The MCAP file of one trial: the given file for a single trial, `<stem>-<seed>.mcap` for several."""
    if record is None:
        return None
    return str(record if n == 1 else record.with_name(f"{record.stem}-{seed}{record.suffix or '.mcap'}"))


def trial_specs(
    run: RunPlan,
    trials: int,
    seed: int,
    finger: str,
    profile: ReplayProfile,
    pert: Perturbation,
    record: Path | None = None,
    series: bool = False,
    frames: int = 0,
    control: MpcSettings | None = None,
) -> list[TrialSpec]:
    """The trials of one plan: seeds seed..seed+trials-1; `control` None is open loop, else MPC."""
    base = TrialSpec(
        plan_json=run.plan_json,
        seed=seed,
        finger=finger,
        profile=profile,
        perturbation=pert,
        series=series,
        frames=frames,
        control=control,
    )
    return [replace(base, seed=seed + i, record=record_path(record, seed + i, trials)) for i in range(trials)]


def run_specs(specs: list[TrialSpec], workers: int) -> tuple[list[dict], float]:
    """Run trials (in `workers` processes when > 1); results in seed order and the wall time [s]."""
    t0 = time.perf_counter()
    if workers <= 1 or len(specs) == 1:
        results = [run_trial(s) for s in specs]
    else:
        with ProcessPoolExecutor(max_workers=min(workers, len(specs))) as pool:
            results = list(pool.map(run_trial, specs))
    return results, time.perf_counter() - t0


def finite(values) -> list[float]:
    """The values that are numbers (None or NaN: a trial without finger contact)."""
    return [v for v in values if v is not None and math.isfinite(v)]


def verdict_counts(results: list[dict]) -> dict:
    """What a list of trial records adds up to: trials, pivoted and as-planned counts, the reasons of
    those not pivoted, the misses of those pivoted, and the median of the drive's RMS [N]."""
    drive_rms = finite(r["drive"]["rms"] for r in results)
    return {
        "trials": len(results),
        "pivoted": sum(r["pivoted"] for r in results),
        "as_planned": sum(r["as_planned"] for r in results),
        "reasons": dict(Counter(r["reason"] for r in results if not r["pivoted"])),
        "misses": dict(Counter(m for r in results if r["pivoted"] for m in r["misses"])),
        "drive_rms_median": statistics.median(drive_rms) if drive_rms else None,
    }


def summarize(results: list[dict], wall: float, workers: int) -> dict:
    """verdict_counts, the pivoted rate, finger-force tracking, the drive's largest peak [N] and
    replay speed; under MPC, `mpc`: replan_summary over every trial's re-plans."""
    counts = verdict_counts(results)
    n = counts["trials"]
    sim = sum(r["sim_time"] for r in results)
    cpu = sum(r["wall_time"] for r in results)
    rel = finite(r["finger_force"]["rms_relative"] for r in results)
    drive_peak = finite(r["drive"]["peak"] for r in results)
    return {
        **counts,
        "pivoted_rate": counts["pivoted"] / n if n else 0.0,
        "finger_force_rms_relative_median": statistics.median(rel) if rel else None,
        "finger_force_within_tolerance": sum(r["finger_force"]["within_tolerance"] for r in results),
        "drive_peak_max": max(drive_peak) if drive_peak else None,
        "sim_seconds_per_wall_second_per_core": sim / cpu if cpu else None,
        "wall_time": round(wall, 3),
        "workers": workers,
        **mpc_summary(results),
    }


def mpc_summary(results: list[dict]) -> dict:
    """{"mpc": replan_summary of the re-plans of the trials that ran under MPC} when any did, else {}."""
    mpc = [r["mpc"] for r in results if "mpc" in r]
    return {"mpc": replan_summary([e for m in mpc for e in m["replans"]])} if mpc else {}


def write_trials(run_dir: Path, payload: dict) -> Path:
    """trials.json in the run directory, written to a temporary file and renamed into place (with
    the umask's mode: mkstemp's 0600 made it unreadable to the group, unlike the run's other files)."""
    return write_text_atomic(run_dir / TRIALS_FILE, json.dumps(payload, indent=1))


def replay_run(
    run: RunPlan,
    trials: int,
    seed: int,
    finger: str,
    profile: ReplayProfile,
    pert: Perturbation,
    record: Path | None = None,
    workers: int = 1,
    write: bool = True,
    frames: int = FRAMES,
    control: MpcSettings | None = None,
) -> dict:
    """Run the trials of one plan (open loop, or MPC with `control`) and (optionally) write
    trials.json with every trial's series and `frames` rendered frames in replay/ beside it
    (store.py); returns the trials.json content."""
    if not 0 <= frames <= MAX_FRAMES:
        raise ValueError(f"frames: expected 0 to {MAX_FRAMES} rendered frames per trial, got {frames}")
    specs = trial_specs(
        run, trials, seed, finger, profile, pert, record, series=write, frames=frames if write else 0, control=control
    )
    results, wall = run_specs(specs, workers)
    payload = {
        "format": TRIALS_FORMAT,
        "plan": run.plan.spec.get("name"),
        "certificate": run.verdict,
        "config": {
            "trials": trials,
            "seed": seed,
            "finger": finger,
            "frames": frames,
            "profile": profile.model_dump(),
            "perturbation": asdict(pert),
            "record": None if record is None else str(record),
            "control": control_config(control),
        },
        "trials": results,
        "summary": summarize(results, wall, workers),
    }
    if write:
        write_trial_files(run.path, results)
        write_trials(run.path, payload)
    return payload
