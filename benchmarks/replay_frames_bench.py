"""What the per-trial series and rendered frames cost a replay trial (issue 11: within 10 %).

    .venv/bin/python benchmarks/replay_frames_bench.py [RUN_DIR] [--reps 3]

Runs the seed-0 trial of a solved plan (default: a fresh compile-solve of specs/gear1-bilevel-mass.yaml)
in this process with each finger, three ways, interleaved, `--reps` times: as `pivotspec study`
runs it (no series, no frames: the replay before issue 11), with the series, and with the series
and 6 frames (what `pivotspec replay` now does by default). Prints the CPU time of the trial (best
of the repetitions; CPU, not wall time, since other work may share the cores) and the cost against
the first. The whole `pivotspec replay` process, imports included, is timed by replay_bench.py.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

from replay_bench import _run_dir

from pivotspec.replay import Perturbation, load_replay_profile, load_run, run_trial, trial_specs

WAYS = (
    ("no series, no frames", {}),
    ("series", {"series": True}),
    ("series + 6 frames", {"series": True, "frames": 6}),
)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", nargs="?")
    parser.add_argument("--reps", type=int, default=3)
    args = parser.parse_args()
    run = load_run(_run_dir(args.run_dir))
    profile = load_replay_profile("default")
    print(f"plan: {run.path}")
    print(f"load average before: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(f"{'finger':9} {'trial':22} {'sim s':>6} {'CPU s (best)':>12} {'median':>7} {'sim/CPU':>8} {'cost':>7}")
    for finger in ("floating", "iiwa"):
        cpu: dict[str, list[float]] = {label: [] for label, _ in WAYS}
        sim = 0.0
        for _ in range(args.reps):
            for label, options in WAYS:
                spec = trial_specs(run, 1, 0, finger, profile, Perturbation(), **options)[0]
                c0 = time.process_time()
                sim = run_trial(spec)["sim_time"]
                cpu[label].append(time.process_time() - c0)
        base = min(cpu[WAYS[0][0]])
        for label, values in cpu.items():
            best = min(values)
            print(
                f"{finger:9} {label:22} {sim:6.2f} {best:12.3f} {statistics.median(values):7.3f} {sim / best:8.2f} "
                f"{100 * (best / base - 1):+6.1f} %"
            )


if __name__ == "__main__":
    main()
