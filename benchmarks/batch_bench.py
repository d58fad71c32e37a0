"""Batch benchmark: the 20-variant batch (12 shipped specs + the 8 gear-1 sweep variants) on Dask.

    .venv/bin/python benchmarks/batch_bench.py            # print the tables
    .venv/bin/python benchmarks/batch_bench.py --write    # also write docs/batch-benchmark.md

Every figure times a whole process as a user runs it:
- `pivotspec batch specs/ specs/sweeps/gear1-mass-mismatch.yaml --workers 1` and `--workers 2` (fresh batch folders):
  the wall time of each and the speed-up (target >= 1.8 on 2 cores);
- the driver's overhead: wall time of the 1-worker batch not spent inside a spec's pipeline
  (compile, solve, check, write: the rows' `worker_time [s]`, measured in the worker); it holds
  process start, validation, cluster start, the solver process's imports and dispatch (target < 3 %);
- per spec, its time in a warm worker (`worker_time [s]`) against a fresh `pivotspec compile-solve`
  process on the same resolved spec (imports and first-use costs paid again): four variants, one
  benchmark and one bilevel spec of each object size (`--all-fresh`: all 20).
"""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PIVOTSPEC = [sys.executable, "-m", "pivotspec"]
INPUTS = [ROOT / "specs", ROOT / "specs" / "sweeps" / "gear1-mass-mismatch.yaml"]
FRESH = ("peg1-benchmark", "peg1-bilevel-mass", "gear1-benchmark", "gear1-bilevel-mass")


def timed(cmd: list[str]) -> float:
    """Wall time of a whole process (it must succeed)."""
    start = time.perf_counter()
    subprocess.run(cmd, check=True, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def run_batch(workers: int, folder: Path) -> tuple[float, list[dict]]:
    wall = timed([*PIVOTSPEC, "batch", *map(str, INPUTS), "--workers", str(workers), "--out", str(folder)])
    return wall, json.loads((folder / "summary.json").read_text())["rows"]


def fresh_processes(folder: Path, names: tuple[str, ...] | None) -> dict[str, float]:
    """Wall time of `pivotspec compile-solve` in a fresh process for the variants `names` (None: all), its resolved
    spec as a file."""
    from pivotspec.rundir import spec_yaml
    from pivotspec.spec import load_specs

    times = {}
    for path in sorted(INPUTS[0].glob("*.yaml")) + [INPUTS[1]]:
        for variant in load_specs(path):
            if names is not None and variant.name not in names:
                continue
            spec_file = folder / f"{variant.name}.yaml"
            spec_file.write_text(spec_yaml(variant))
            times[variant.name] = timed([*PIVOTSPEC, "compile-solve", str(spec_file), "--out", str(folder / "runs")])
    return times


def tables(w1: float, rows1: list[dict], w2: float, rows2: list[dict], fresh: dict[str, float]) -> str:
    inside = sum(r["worker_time [s]"] for r in rows1)
    inside2 = sum(r["worker_time [s]"] for r in rows2)
    overhead = w1 - inside
    load = os.getloadavg()
    lines = [
        "# Batch benchmark",
        "",
        (
            f"Machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}; load "
            "average at the end "
            f"{load[0]:.1f} / {load[1]:.1f} / {load[2]:.1f} (1 / 5 / 15 min; other jobs shared the machine)."
        ),
        "Command: `.venv/bin/python benchmarks/batch_bench.py --write`; every time is a whole process's wall time.",
        "",
        "## The 20-variant batch (`pivotspec batch specs/ specs/sweeps/gear1-mass-mismatch.yaml`)",
        "",
        "| workers | wall [s] | sum of per-spec pipeline times [s] | speed-up | target |",
        "| --- | --- | --- | --- | --- |",
        f"| 1 | {w1:.1f} | {inside:.1f} | 1 | |",
        f"| 2 | {w2:.1f} | {inside2:.1f} | {w1 / w2:.2f} | >= 1.8 |",
        "",
        (
            f"Driver overhead (1 worker): {overhead:.1f} s = {100 * overhead / w1:.1f} % of the batch (target < 3 %): "
            "wall time not spent inside a spec's compile, solve, check and write (process start, validation, "
            "cluster start, the solver process's imports, dispatch, summary)."
        ),
        "",
        "## Per spec: warm worker against a fresh `pivotspec compile-solve` process",
        "",
        "| variant | warm worker [s] | fresh process [s] | ratio |",
        "| --- | --- | --- | --- |",
    ]
    for r in (r for r in rows1 if r["name"] in fresh):
        lines.append(
            f"| {r['name']} | {r['worker_time [s]']:.2f} | {fresh[r['name']]:.2f} | "
            f"{r['worker_time [s]'] / fresh[r['name']]:.2f} |"
        )
    total, warm = sum(fresh.values()), sum(r["worker_time [s]"] for r in rows1 if r["name"] in fresh)
    lines += [
        "",
        (
            f"Total of these: warm {warm:.1f} s against fresh {total:.1f} s ({total - warm:.1f} s of imports and "
            f"first-use costs saved, ratio {warm / total:.2f})."
        ),
    ]
    return "\n".join(lines) + "\n"


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        w1, rows1 = run_batch(1, tmp / "w1")
        w2, rows2 = run_batch(2, tmp / "w2")
        assert all(r["verdict"] == "certified" for r in rows1 + rows2), "every variant must be certified"
        fresh = fresh_processes(tmp, None if "--all-fresh" in sys.argv else FRESH)
    text = tables(w1, rows1, w2, rows2, fresh)
    print(text)
    if "--write" in sys.argv:
        (ROOT / "docs" / "batch-benchmark.md").write_text(text)


if __name__ == "__main__":
    main()
