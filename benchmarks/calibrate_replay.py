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

from pivotspec.replay import Perturbation, ReplayProfile, load_replay_profile, load_run, run_specs, trial_specs
from pivotspec.replay.fingers import finger, fingers
from pivotspec.replay.profiles import PROFILES
from pivotspec.spec import load_spec
from pivotspec.study.massmismatch import plan_all

PLANS = [
    f"{family}{obj}-{form}.yaml"
    for family in ("", "exec/")
    for obj in ("gear2", "peg2")
    for form in ("benchmark", "bilevel-mass")
]
FINGERS = fingers()  # every registered finger
STIFFNESS = (15.0, 30.0, 60.0)  # N/m
LEAD_KNOTS = (0.5, 1.0, 2.0, 4.0)
CONE_FRACTION = (0.7, 1.0)
RADIUS = (0.001, 0.004)  # m
SHARED = (LEAD_KNOTS, CONE_FRACTION, RADIUS)  # one value for both fingers
LEVELS = {"soft": 0.5, "default": 1.0, "stiff": 2.0}  # stiffness factor of each shipped profile


def overrides(stiffness: dict[str, float], shared: tuple, factor: float = 1.0) -> dict:
    """The profile fields a candidate sets: each finger's section for its stiffness [N/m] at the
    level `factor` (`Finger.calibration_fields`) and the shared (lead [knots], cone fraction,
    fingertip radius [m])."""
    lead, cone, radius = shared
    return {
        "fingertip_radius": radius,
        "schedule": {"lead_knots": lead, "cone_fraction": cone},
        **{f: finger(f).calibration_fields(k, factor) for f, k in stiffness.items()},
    }


def profile_for(stiffness: float, *shared, names: tuple[str, ...] = FINGERS) -> ReplayProfile:
    """The reference profile (the code's defaults) with a candidate's constants, every finger at `stiffness`."""
    data = ReplayProfile().model_dump()
    for field, value in overrides(dict.fromkeys(names, stiffness), shared).items():
        data[field] = data[field] | value if isinstance(value, dict) else value
    return ReplayProfile.model_validate(data | {"name": "candidate"})


def shipped_shared() -> tuple:
    """The shipped default profile's shared constants (lead, cone fraction, fingertip radius), for
    calibrating a new finger without choosing them again."""
    prof = load_replay_profile("default")
    return (prof.schedule.lead_knots, prof.schedule.cone_fraction, prof.fingertip_radius)


def score(results: list[dict]) -> tuple:
    """The criterion's key (larger is better): as planned, pivoted, minus the median drive [N]."""
    drive = statistics.median(r["drive"]["rms"] for r in results)
    return (sum(r["as_planned"] for r in results), sum(r["pivoted"] for r in results), -round(drive, 4))


def run_candidates(
    runs, workers: int, names: tuple[str, ...] = FINGERS, options: tuple = SHARED
) -> dict[tuple, list[dict]]:
    """Every (finger, stiffness, lead, cone, radius) candidate's trials on every calibration plan."""
    batch, owners = [], []
    for name, k, *shared in itertools.product(names, STIFFNESS, *options):
        prof = profile_for(k, *shared, names=names)
        for run in runs:
            batch += trial_specs(run, 1, 0, name, prof, Perturbation())
            owners.append((name, k, *shared))
    results, wall = run_specs(batch, workers)
    print(f"{len(results)} calibration trials in {wall:.0f} s on {workers} processes")
    grouped: dict[tuple, list[dict]] = {}
    for owner, result in zip(owners, results):
        grouped.setdefault(owner, []).append(result)
    return grouped


def choose(
    grouped: dict[tuple, list[dict]], names: tuple[str, ...] = FINGERS, options: tuple = SHARED
) -> tuple[tuple, dict[str, float], dict]:
    """((lead, cone, radius), stiffness per finger, the per-finger scores) by the module's criterion,
    over the fingers `names` and the shared constants' `options`."""
    best = None
    for shared in itertools.product(*options):
        per_finger = {f: max(STIFFNESS, key=lambda k: (score(grouped[(f, k, *shared)]), -k)) for f in names}
        scores = {f: score(grouped[(f, per_finger[f], *shared)]) for f in names}
        total = tuple(sum(s[i] for s in scores.values()) for i in range(3))
        key = (total, *(-x for x in shared))
        if best is None or key > best[0]:
            best = (key, shared, per_finger, scores)
    return best[1:]


def print_table(grouped: dict[tuple, list[dict]], n_plans: int) -> None:
    print(
        f"{'finger':9} {'K N/m':>6} {'lead':>5} {'cone':>5} {'r mm':>5} {'as planned':>11} {'pivoted':>8} {'drive N':>8}  failures / misses"
    )
    for (name, k, lead, cone, radius), res in sorted(grouped.items()):
        planned, pivoted, drive = score(res)
        why = ", ".join(
            sorted(f"{r['plan_name']}: {r['reason'] or '+'.join(r['misses'])}" for r in res if not r["as_planned"])
        )
        print(
            f"{name:9} {k:6g} {lead:5g} {cone:5g} {1e3 * radius:5g} {planned:>5}/{n_plans:<5} {pivoted:>4}/{n_plans:<3} {-drive:8.3f}  {why}"
        )


def write_profiles(shared: tuple, stiffness: dict[str, float], why: str) -> None:
    """The shipped profiles: the choice at three stiffness levels (an arm's damping raised when stiff)."""
    for name, factor in LEVELS.items():
        fields = overrides(stiffness, shared, factor)
        description = (
            f"{name} impedance ({factor:g} x calibrated: "
            + ", ".join(f"{f} {factor * k:g} N/m" for f, k in stiffness.items())
            + f"), drive lead {shared[0]:g} knots"
        )
        text = yaml.safe_dump(
            {"description": description, **fields}, sort_keys=False, default_flow_style=None, width=120
        )
        header = (
            f'# Written by benchmarks/calibrate_replay.py (docs/replay.md, "Calibration"): {why}\n'
            f"# This level: {factor:g} x the calibrated stiffness. Edit the calibration, not this file.\n"
        )
        (PROFILES / f"{name}.yaml").write_text(header + text)
        print(f"wrote {PROFILES / f'{name}.yaml'}")


def shipped_stiffness() -> dict[str, float]:
    """Each registered finger's calibrated stiffness [N/m] in the shipped default profile (the field
    its `calibration_fields` sets first), for the fingers the profile has a section for."""
    prof = load_replay_profile("default")
    given = prof.model_extra or {}
    return {
        f: float(getattr(prof.section(f), next(iter(finger(f).calibration_fields(1.0, 1.0)))))
        for f in FINGERS
        if f in given
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--out", type=Path, default=ROOT / "runs" / "calibration", help="run directories of the calibration plans"
    )
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--dry-run", action="store_true", help="print the choice without writing the profiles")
    ap.add_argument(
        "--fingers",
        help="comma-separated: calibrate only these fingers' stiffness, with the shipped shared "
        "constants and the other fingers' shipped stiffness kept (a finger added after the calibration)",
    )
    args = ap.parse_args()
    names = FINGERS if args.fingers is None else tuple(f.strip() for f in args.fingers.split(","))
    for name in names:
        finger(name)  # an unknown name: the registered ones
    options = SHARED if args.fingers is None else tuple((v,) for v in shipped_shared())
    specs = [load_spec(ROOT / "specs" / name) for name in PLANS]
    runs = [load_run(p) for p in plan_all(specs, args.out, args.workers)]
    bad = [r.plan.spec["name"] for r in runs if r.verdict != "certified"]
    if bad:
        sys.exit(f"calibration plans not certified: {', '.join(bad)}")
    grouped = run_candidates(runs, args.workers, names, options)
    for res in grouped.values():
        for run, r in zip(runs, res):
            r["plan_name"] = run.plan.spec["name"]
    print("calibration plans (planned mass, no noise, seed 0): " + ", ".join(r.plan.spec["name"] for r in runs))
    print_table(grouped, len(runs))
    shared, stiffness, scores = choose(grouped, names, options)
    lead, cone, radius = shared
    why = (
        f"lead {lead:g} knots, cone fraction {cone:g}, fingertip radius {1e3 * radius:g} mm, stiffness "
        + ", ".join(f"{f} {k:g} N/m" for f, k in stiffness.items())
        + f"; as planned / pivoted of {len(runs)}: "
        + ", ".join(f"{f} {s[0]}/{s[1]} (drive {-s[2]:.3f} N)" for f, s in scores.items())
    )
    if args.fingers is not None:  # the earlier calibration's line stays, this one is added
        earlier = (PROFILES / "default.yaml").read_text().splitlines()[0].split(": ", 1)[1]
        why = f"{earlier}; then {why} (the shared constants kept)"
        stiffness = shipped_stiffness() | stiffness
    print("criterion: most as planned, then most pivoted, then the smallest median drive, then the smaller constants")
    print(f"chosen: {why}")
    if not args.dry_run:
        write_profiles(shared, stiffness, why)


if __name__ == "__main__":
    main()
