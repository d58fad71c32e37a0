"""MPC re-solve times inside the replay loop (issue 27's first two targets).

    .venv/bin/python benchmarks/mpc_bench.py [--trials 4] [--spec specs/exec/gear1-bilevel-mass.yaml]

Compile-solves the spec (gear 1, mass-robust, N = 60, the execution limits: the gear-1 plan that
runs its whole pivot, so every trial re-plans about 60 times), then replays it as a user does,
each case one whole `pivotspec replay RUN_DIR --control ... --workers 1` process: open loop, and
MPC at the default period (the plan's dt) with the measured latency and with latency 0, without
and with the study's noise (friction error 0.1, force noise 0.05 N). Each re-solve's time is the
whole `Planner.solve` call inside the loop, Python included, as trials.json records it.
Compared against the targets: median <= dt (0.1 s), p95 <= 2 dt, failed or overrun < 1 %; and
against open loop for the outcome.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CLI = [sys.executable, "-m", "pivotspec"]
NOISE = ["--mu-noise", "0.1", "--force-noise", "0.05N"]
CASES = [  # (label, replay options)
    ("open loop", ["--control", "open"]),
    ("mpc, latency measured", ["--control", "mpc"]),
    ("mpc, latency 0", ["--control", "mpc", "--mpc-latency", "0"]),
    ("open loop, noise", ["--control", "open", *NOISE]),
    ("mpc, latency measured, noise", ["--control", "mpc", *NOISE]),
]


def run_dir(spec: Path, out: Path) -> Path:
    subprocess.run(
        CLI + ["compile-solve", str(spec), "--out", str(out), "--no-figures"], check=True, capture_output=True, cwd=ROOT
    )
    return next(d for d in out.iterdir() if d.is_dir())


def replay(run: Path, trials: int, options: list[str]) -> dict:
    """One whole replay process: its wall time [s] and trials.json's summary."""
    start = time.perf_counter()
    proc = subprocess.run(
        CLI + ["replay", str(run), "--trials", str(trials), "--workers", "1", "--frames", "0", *options],
        check=False,
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    if proc.returncode:
        raise SystemExit(f"replay {' '.join(options)} failed: {proc.stdout[-800:]}{proc.stderr[-800:]}")
    return {"wall": time.perf_counter() - start, **json.loads((run / "trials.json").read_text())["summary"]}


def row(label: str, s: dict) -> str:
    head = f"| {label} | {s['pivoted']}/{s['trials']} | {s['as_planned']}/{s['trials']} | {s['wall']:.0f} s |"
    m = s.get("mpc")
    if not m:
        return head + " - | - | - | - |"
    bad = m["failed"] + m["overrun"]
    return head + (
        f" {m['count']} | {m['failed']} | {m['overrun']} ({100 * bad / m['count']:.1f} % either) |"
        f" {m['solve_time_median']:.3f} / {m['solve_time_p95']:.3f} / {m['solve_time_max']:.3f} |"
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=4)
    ap.add_argument("--spec", type=Path, default=ROOT / "specs" / "exec" / "gear1-bilevel-mass.yaml")
    args = ap.parse_args()
    print(
        f"spec: {args.spec}; {args.trials} trials a case, seeds 0..{args.trials - 1}, floating finger, default profile"
    )
    print(
        f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} before; Python "
        f"{sys.version.split()[0]}"
    )
    print("targets: re-solve median <= dt (0.1 s), p95 <= 2 dt (0.2 s); failed or overrun < 1 %; baseline: open loop")
    with tempfile.TemporaryDirectory(prefix="mpc-bench-") as tmp:
        run = run_dir(args.spec, Path(tmp))
        print(
            "\n| case | pivoted | as planned | replay wall | re-plans | failed | overrun | solve time median / p95 / "
            "max [s] |"
        )
        print("|---|---|---|---|---|---|---|---|")
        for label, options in CASES:
            print(row(label, replay(run, args.trials, options)), flush=True)
    print(f"\nload average after: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
