"""Replay a plan in PyBullet and read its trials: solve a shipped spec (or take a run directory),
replay it on a part heavier than planned with uncertain frictions, print each trial's verdict (docs/python-api.md).

    .venv/bin/python examples/replay_trials.py --out /tmp/pivotspec-replay [--run RUN_DIR] [--trials 2]

Writes the run directory (with trials.json and replay/) under --out (default: a new temporary
folder), or trials.json into the given --run; nothing into the repository.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import pivotspec as ps

#: the execution-limited gear-2 plan: one of those the replay's controller is calibrated on (docs/replay.md)
SPEC = Path(__file__).resolve().parents[1] / "specs" / "exec" / "gear2-bilevel-mass.yaml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--out", type=Path, default=None, help="parent folder of the run directory (default: a temp dir)"
    )
    parser.add_argument("--run", type=Path, default=None, help="replay this run directory instead of solving the spec")
    parser.add_argument("--trials", type=int, default=2, help="number of seeded trials")
    parser.add_argument("--heavier", type=float, default=1.05, help="true mass / planned mass")
    args = parser.parse_args()

    run = args.run or ps.solve(SPEC, out=args.out or Path(tempfile.mkdtemp(prefix="pivotspec-"))).path
    assert run is not None  # ps.solve writes the run directory unless write=False
    planned = ps.load_spec(run / "spec.yaml").object.mass  # kg, as the plan was made for
    # every trial draws its own friction errors (5 % std per contact pair) from its seed
    replay = ps.replay(run, trials=args.trials, true_mass=args.heavier * planned, mu_noise=0.05, frames=0)
    for trial in replay.trials:
        when = "" if trial.time_of_failure is None else f" at {trial.time_of_failure:.2f} s"
        print(
            f"seed {trial.seed}: pivoted {trial.pivoted}, as planned {trial.as_planned} "
            f"(misses: {', '.join(trial.misses) or 'none'}), reason {trial.reason}{when}; "
            f"finger force rms error {100 * trial.record['finger_force']['rms_relative']:.1f} %"
        )
    print(f"{replay.pivoted}/{len(replay.trials)} pivoted, {replay.as_planned} as planned; trials: {replay.path}")


if __name__ == "__main__":
    main()
