"""Calibrate the replay controller on plans the mass-mismatch study does not replay, and write the
chosen constants into the shipped replay profiles (docs/replay.md, "Calibration").

    .venv/bin/python benchmarks/calibrate_replay.py [--out runs/calibration] [--workers N] [--dry-run]
    .venv/bin/python benchmarks/calibrate_replay.py --fingers NAME [--field FIELD=V1,V2,...] ...  (a finger added later)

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


def overrides(
    stiffness: dict[str, float], shared: tuple, factor: float = 1.0, fields: dict[str, dict[str, float]] | None = None
) -> dict:
    """The profile fields a candidate sets: each finger's section for its stiffness [N/m] at the
    level `factor` (`Finger.calibration_fields`; it wins, so the `stiff` level raises an arm's
    damping) over that finger's calibrated section `fields` (`--field`, none by default), and the
    shared (lead [knots], cone fraction, fingertip radius [m])."""
    lead, cone, radius = shared
    extra = fields or {}
    return {
        "fingertip_radius": radius,
        "schedule": {"lead_knots": lead, "cone_fraction": cone},
        **{f: extra.get(f, {}) | finger(f).calibration_fields(k, factor) for f, k in stiffness.items()},
    }


def profile_for(
    stiffness: float, *shared, names: tuple[str, ...] = FINGERS, fields: dict[str, float] | None = None
) -> ReplayProfile:
    """The reference profile (the code's defaults) with a candidate's constants, every finger at
    `stiffness` and its section `fields` (when given)."""
    data = ReplayProfile().model_dump()
    extra = dict.fromkeys(names, fields or {})
    for field, value in overrides(dict.fromkeys(names, stiffness), shared, fields=extra).items():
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
    runs,
    workers: int,
    names: tuple[str, ...] = FINGERS,
    options: tuple = SHARED,
    fields: dict[str, float] | None = None,
) -> dict[tuple, list[dict]]:
    """Every (finger, stiffness, lead, cone, radius) candidate's trials on every calibration plan
    (the fingers' sections with `fields` set, when given)."""
    batch, owners = [], []
    for name, k, *shared in itertools.product(names, STIFFNESS, *options):
        prof = profile_for(k, *shared, names=names, fields=fields)
        for run in runs:
            batch += trial_specs(run, 1, 0, name, prof, Perturbation())
            owners.append((name, k, *shared))
    results, wall = run_specs(batch, workers)
    print(f"{len(results)} calibration trials in {wall:.0f} s on {workers} processes")
    grouped: dict[tuple, list[dict]] = {}
    for owner, result in zip(owners, results):
        grouped.setdefault(owner, []).append(result)
    for res in grouped.values():
        for run, r in zip(runs, res):
            r["plan_name"] = run.plan.spec["name"]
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
        f"{'finger':9} {'K N/m':>6} {'lead':>5} {'cone':>5} {'r mm':>5} {'as planned':>11} {'pivoted':>8} "
        f"{'drive N':>8}  failures / misses"
    )
    for (name, k, lead, cone, radius), res in sorted(grouped.items()):
        planned, pivoted, drive = score(res)
        why = ", ".join(
            sorted(f"{r['plan_name']}: {r['reason'] or '+'.join(r['misses'])}" for r in res if not r["as_planned"])
        )
        print(
            f"{name:9} {k:6g} {lead:5g} {cone:5g} {1e3 * radius:5g} {planned:>5}/{n_plans:<5} "
            f"{pivoted:>4}/{n_plans:<3} {-drive:8.3f}  {why}"
        )


def write_profiles(shared: tuple, stiffness: dict[str, float], why: str, extra: dict[str, dict[str, float]]) -> None:
    """The shipped profiles: the choice at three stiffness levels (an arm's damping raised when
    stiff), each finger's calibrated section fields `extra` at every level."""
    for name, factor in LEVELS.items():
        fields = overrides(stiffness, shared, factor, extra)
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


def shipped_fields() -> dict[str, dict[str, float]]:
    """Each finger's section fields that the shipped default profile sets beyond its stiffness (a
    finger calibrated with `--field`), kept when other fingers are calibrated."""
    prof = load_replay_profile("default")
    out = {}
    for f, section in (prof.model_extra or {}).items():
        own = section.model_fields_set - set(finger(f).calibration_fields(1.0, 1.0))
        if own:
            out[f] = {k: getattr(section, k) for k in sorted(own)}
    return out


def parse_grid(texts: list[str], names: tuple[str, ...]) -> dict[str, tuple[float, ...]]:
    """`--field NAME=V1,V2,...` options as {field: candidates}; exits naming the problem for a field
    that a finger's section lacks or values that are not numbers."""
    grid = {}
    for text in texts:
        field, _, values = text.partition("=")
        for name in names:
            if field not in finger(name).Section.model_fields:
                sys.exit(
                    f"--field {text}: {name}'s section has no field {field!r} "
                    f"(it has {', '.join(finger(name).Section.model_fields)})"
                )
        try:
            grid[field] = tuple(float(v) for v in values.split(","))
        except ValueError:
            sys.exit(f"--field {text}: expected FIELD=comma-separated numbers")
    return grid


def calibrate(
    runs, workers: int, names: tuple[str, ...], options: tuple, grid: dict[str, tuple[float, ...]]
) -> tuple[dict[tuple, list[dict]], tuple, dict[str, float]]:
    """The candidates' trials, the choice ((lead, cone, radius), stiffness per finger, scores) and
    the chosen section fields: every combination of the `grid`'s values is a set of candidates of
    its own, and the best by the same criterion (then the smaller values) wins ({} without a grid)."""
    best = None
    for values in itertools.product(*grid.values()):
        fields = dict(zip(grid, values))
        grouped = run_candidates(runs, workers, names, options, fields)
        chosen = choose(grouped, names, options)
        key = (tuple(sum(s[i] for s in chosen[2].values()) for i in range(3)), *(-v for v in values))
        if grid:
            print(", ".join(f"{k} {v:g}" for k, v in fields.items()) + ":")
            print_table(grouped, len(runs))
        if best is None or key > best[0]:
            best = (key, grouped, chosen, fields)
    assert best is not None  # itertools.product of no fields still yields one (empty) combination
    return best[1], best[2], best[3]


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
    ap.add_argument(
        "--field",
        action="append",
        default=[],
        metavar="FIELD=V1,V2,...",
        help="with --fingers: candidates for a field of their sections, chosen with the stiffness by the same "
        "criterion (repeat for several fields: every combination)",
    )
    args = ap.parse_args()
    if args.field and args.fingers is None:
        sys.exit("--field: only with --fingers (the fingers whose sections it sets)")
    names = FINGERS if args.fingers is None else tuple(f.strip() for f in args.fingers.split(","))
    for name in names:
        finger(name)  # an unknown name: the registered ones
    grid = parse_grid(args.field, names)
    options = SHARED if args.fingers is None else tuple((v,) for v in shipped_shared())
    specs = [load_spec(ROOT / "specs" / name) for name in PLANS]
    runs = [load_run(p) for p in plan_all(specs, args.out, args.workers)]
    bad = [r.plan.spec["name"] for r in runs if r.verdict != "certified"]
    if bad:
        sys.exit(f"calibration plans not certified: {', '.join(bad)}")
    grouped, (shared, stiffness, scores), chosen = calibrate(runs, args.workers, names, options, grid)
    print("calibration plans (planned mass, no noise, seed 0): " + ", ".join(r.plan.spec["name"] for r in runs))
    print_table(grouped, len(runs))
    lead, cone, radius = shared
    extra = dict.fromkeys(names, chosen) if chosen else {}
    why = (
        f"lead {lead:g} knots, cone fraction {cone:g}, fingertip radius {1e3 * radius:g} mm, stiffness "
        + ", ".join(f"{f} {k:g} N/m" for f, k in stiffness.items())
        + "".join(f", {f} {k} {v:g}" for f, given in extra.items() for k, v in given.items())
        + f"; as planned / pivoted of {len(runs)}: "
        + ", ".join(f"{f} {s[0]}/{s[1]} (drive {-s[2]:.3f} N)" for f, s in scores.items())
    )
    if args.fingers is not None:  # the earlier calibrations' line stays (but for these fingers'), this one is added
        earlier = (PROFILES / "default.yaml").read_text().splitlines()[0].split(": ", 1)[1].split("; then ")
        kept = [earlier[0], *(part for part in earlier[1:] if not any(f"stiffness {name} " in part for name in names))]
        why = "; then ".join([*kept, f"{why} (the shared constants kept)"])
        stiffness = shipped_stiffness() | stiffness
        extra = {f: given for f, given in shipped_fields().items() if f not in names} | extra
    print("criterion: most as planned, then most pivoted, then the smallest median drive, then the smaller constants")
    print(f"chosen: {why}")
    if not args.dry_run:
        write_profiles(shared, stiffness, why, extra)


if __name__ == "__main__":
    main()
