"""Calibrate the replay controller on plans the mass-mismatch study does not replay, and write the
chosen constants into the shipped replay profiles (docs/replay.md, "Calibration").

    .venv/bin/python benchmarks/calibrate_replay.py [--out runs/calibration] [--workers N] [--dry-run]

Calibration plans: gear 2 and peg 2 (the study replays gear 1 and peg 1), benchmark and bilevel-mass,
paper-faithful (specs/) and execution-limited (specs/exec/), each replayed at its own planned mass
with no friction error and no force noise, with both fingers. Candidates: every combination of
the impedance stiffness (floating finger, and the arm along and across the planned force alike),
the drive's lead in knots (`schedule.lead_knots`), the feed-forward's cone fraction and the
fingertip's radius (the plans model a point finger; a sphere that cannot roll moves its contact
point r dtheta along the face while it sticks: 6.3 mm over a pivot for 4 mm).

Criterion, per finger for its stiffness and over both fingers for the shared schedule constants,
lexicographic: (1) most calibration trials `as_planned` (pivoted, settled, the finger force within
the judge's tolerance, the plan's timeline kept), (2) most `pivoted`, (3) the smallest drive (the
median over the trials of the controller's own RMS contribution beyond the plan's feed-forward),
(4) the smaller stiffness, lead, cone fraction and radius. The default profile gets the choice; `stiff`
twice its stiffness and `soft` half, everything else equal. The study's table must not feed back
into these constants: change the candidates or the criterion here, and rerun.
"""

from __future__ import annotations

import argparse
import itertools
import statistics
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pivotspec.replay import Perturbation, ReplayProfile, load_run, run_specs, trial_specs
from pivotspec.replay.profiles import PROFILES
from pivotspec.spec import load_spec
from pivotspec.study.massmismatch import plan_all

PLANS = [f"{family}{obj}-{form}.yaml" for family in ("", "exec/") for obj in ("gear2", "peg2")
         for form in ("benchmark", "bilevel-mass")]
FINGERS = ("floating", "iiwa")
STIFFNESS = (15.0, 30.0, 60.0)  # N/m
LEAD_KNOTS = (0.5, 1.0, 2.0, 4.0)
CONE_FRACTION = (0.7, 1.0)
RADIUS = (0.001, 0.004)  # m
SHARED = (LEAD_KNOTS, CONE_FRACTION, RADIUS)  # one value for both fingers
LEVELS = {"soft": 0.5, "default": 1.0, "stiff": 2.0}  # stiffness factor of each shipped profile
STIFF_ARM_DAMPING = 15.0  # N s/m: the arm's damping at the stiff level (replay-notes: 10 rang at 60 N/m)


def overrides(floating: float, iiwa: float, shared: tuple, arm_damping: float | None = None) -> dict:
    """The profile fields a candidate sets: the stiffness of each finger [N/m] and the shared
    (lead [knots], cone fraction, fingertip radius [m]); the arm's damping [N s/m] when given."""
    lead, cone, radius = shared
    arm = {"stiffness_along": iiwa, "stiffness_across": iiwa} | ({"damping": arm_damping} if arm_damping else {})
    return {"fingertip_radius": radius, "schedule": {"lead_knots": lead, "cone_fraction": cone},
            "floating": {"stiffness": floating}, "iiwa": arm}


def profile_for(stiffness: float, *shared) -> ReplayProfile:
    """The reference profile (the code's defaults) with a candidate's constants, both fingers at `stiffness`."""
    data = ReplayProfile().model_dump()
    for field, value in overrides(stiffness, stiffness, shared).items():
        data[field] = data[field] | value if isinstance(value, dict) else value
    return ReplayProfile.model_validate(data | {"name": "candidate"})


def score(results: list[dict]) -> tuple:
    """The criterion's key (larger is better): as planned, pivoted, minus the median drive [N]."""
    drive = statistics.median(r["drive"]["rms"] for r in results)
    return (sum(r["as_planned"] for r in results), sum(r["pivoted"] for r in results), -round(drive, 4))


def run_candidates(runs, workers: int) -> dict[tuple, list[dict]]:
    """Every (finger, stiffness, lead, cone, radius) candidate's trials on every calibration plan."""
    batch, owners = [], []
    for finger, k, *shared in itertools.product(FINGERS, STIFFNESS, *SHARED):
        prof = profile_for(k, *shared)
        for run in runs:
            batch += trial_specs(run, 1, 0, finger, prof, Perturbation())
            owners.append((finger, k, *shared))
    results, wall = run_specs(batch, workers)
    print(f"{len(results)} calibration trials in {wall:.0f} s on {workers} processes")
    grouped: dict[tuple, list[dict]] = {}
    for owner, result in zip(owners, results):
        grouped.setdefault(owner, []).append(result)
    return grouped


def choose(grouped: dict[tuple, list[dict]]) -> tuple[tuple, dict[str, float], dict]:
    """((lead, cone, radius), stiffness per finger, the per-finger scores) by the module's criterion."""
    best = None
    for shared in itertools.product(*SHARED):
        per_finger = {f: max(STIFFNESS, key=lambda k: (score(grouped[(f, k, *shared)]), -k)) for f in FINGERS}
        scores = {f: score(grouped[(f, per_finger[f], *shared)]) for f in FINGERS}
        total = tuple(sum(s[i] for s in scores.values()) for i in range(3))
        key = (total, *(-x for x in shared))
        if best is None or key > best[0]:
            best = (key, shared, per_finger, scores)
    return best[1:]


def print_table(grouped: dict[tuple, list[dict]], n_plans: int) -> None:
    print(f"{'finger':9} {'K N/m':>6} {'lead':>5} {'cone':>5} {'r mm':>5} {'as planned':>11} {'pivoted':>8} {'drive N':>8}  failures / misses")
    for (finger, k, lead, cone, radius), res in sorted(grouped.items()):
        planned, pivoted, drive = score(res)
        why = ", ".join(sorted(f"{r['plan_name']}: {r['reason'] or '+'.join(r['misses'])}" for r in res
                               if not r["as_planned"]))
        print(f"{finger:9} {k:6g} {lead:5g} {cone:5g} {1e3 * radius:5g} {planned:>5}/{n_plans:<5} {pivoted:>4}/{n_plans:<3} {-drive:8.3f}  {why}")


def write_profiles(shared: tuple, stiffness: dict[str, float], why: str) -> None:
    """The shipped profiles: the choice at three stiffness levels (the arm's damping raised when stiff)."""
    for name, factor in LEVELS.items():
        k = {f: factor * stiffness[f] for f in FINGERS}
        fields = overrides(k["floating"], k["iiwa"], shared, STIFF_ARM_DAMPING if factor > 1 else None)
        description = (f"{name} impedance ({factor:g} x calibrated: floating {k['floating']:g} N/m, iiwa {k['iiwa']:g} N/m), "
                       f"drive lead {shared[0]:g} knots")
        text = yaml.safe_dump({"description": description, **fields}, sort_keys=False, default_flow_style=None, width=120)
        header = (f"# Written by benchmarks/calibrate_replay.py (docs/replay.md, \"Calibration\"): {why}\n"
                  f"# This level: {factor:g} x the calibrated stiffness. Edit the calibration, not this file.\n")
        (PROFILES / f"{name}.yaml").write_text(header + text)
        print(f"wrote {PROFILES / f'{name}.yaml'}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "runs" / "calibration", help="run directories of the calibration plans")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--dry-run", action="store_true", help="print the choice without writing the profiles")
    args = ap.parse_args()
    specs = [load_spec(ROOT / "specs" / name) for name in PLANS]
    runs = [load_run(p) for p in plan_all(specs, args.out, args.workers)]
    bad = [r.plan.spec["name"] for r in runs if r.verdict != "certified"]
    if bad:
        sys.exit(f"calibration plans not certified: {', '.join(bad)}")
    grouped = run_candidates(runs, args.workers)
    for res in grouped.values():
        for run, r in zip(runs, res):
            r["plan_name"] = run.plan.spec["name"]
    print("calibration plans (planned mass, no noise, seed 0): " + ", ".join(r.plan.spec["name"] for r in runs))
    print_table(grouped, len(runs))
    shared, stiffness, scores = choose(grouped)
    lead, cone, radius = shared
    why = (f"lead {lead:g} knots, cone fraction {cone:g}, fingertip radius {1e3 * radius:g} mm, "
           f"stiffness floating {stiffness['floating']:g} N/m, "
           f"iiwa {stiffness['iiwa']:g} N/m; as planned / pivoted of {len(runs)}: "
           + ", ".join(f"{f} {s[0]}/{s[1]} (drive {-s[2]:.3f} N)" for f, s in scores.items()))
    print("criterion: most as planned, then most pivoted, then the smallest median drive, then the smaller constants")
    print(f"chosen: {why}")
    if not args.dry_run:
        write_profiles(shared, stiffness, why)


if __name__ == "__main__":
    main()
