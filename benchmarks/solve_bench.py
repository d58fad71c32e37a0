"""Compile-solve benchmark: whole processes against the fair hand-written baseline, horizon scaling,
kkt vs aligned, and a warm in-process re-solve.

    .venv/bin/python benchmarks/solve_bench.py                   # print the tables (full run)
    .venv/bin/python benchmarks/solve_bench.py --write           # also write docs/solve-benchmark.md
    .venv/bin/python benchmarks/solve_bench.py --quick           # gear1-bilevel-mass only, N = 15, 60, 240
    .venv/bin/python benchmarks/solve_bench.py --runs 5          # rounds of the target spec (default 3)

Compared against: benchmarks/opti_baseline.py, the same robust plan written by hand with CasADi's
Opti (aligned form, homotopy 1e-2 .. 1e-6, IPOPT defaults with tol 1e-8), run as its own process
alternating with pivotspec's in the same session. Every pivotspec figure is a whole process as a
user runs it: `pivotspec compile-solve SPEC --no-check --no-figures` and the same with the check;
the split comes from the run's plan.json (compile = Pyomo model, NL, CasADi, both stages; IPOPT =
time inside the solver calls) and run.json (wall of the solve). The target spec (gear1-bilevel-mass)
gets `--runs` alternating rounds (medians), every other spec one round, so that the full run stays
under 10 minutes on an idle 2-core machine.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SPECS = sorted((ROOT / "specs").glob("*.yaml"))
HORIZONS = (15, 30, 60, 120, 240)
TARGET = "gear1-bilevel-mass"
PIVOTSPEC = str(Path(sys.executable).with_name("pivotspec"))
BASELINE = ROOT / "benchmarks" / "opti_baseline.py"


def spec_variant(path: Path, horizon: int | None = None, reformulation: str | None = None) -> Path:
    """A spec file that extends `path` with another horizon or reformulation (every dependent default
    follows), written next to the temporary outputs."""
    lines = ["pivotspec: 1", f"extends: {path.resolve()}"]
    lines += [f"task: {{horizon: {horizon}}}"] if horizon else []
    lines += [f"robustness: {{reformulation: {reformulation}}}"] if reformulation else []
    fd, name = tempfile.mkstemp(suffix=".yaml", prefix=f"{path.stem}-")
    with os.fdopen(fd, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    return Path(name)


def _ipopt_time(plan: dict) -> float:
    return sum(h["time"] for stage in plan["solver"]["stages"] for h in stage["history"])


def whole_process(spec: Path, check: bool) -> dict:
    """`pivotspec compile-solve` in a fresh process: its wall and the split from its run directory."""
    with tempfile.TemporaryDirectory(prefix="pivotspec-bench-") as out:
        cmd = [PIVOTSPEC, "compile-solve", str(spec), "--no-figures", "-o", out] + ([] if check else ["--no-check"])
        start = time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
        wall = time.perf_counter() - start
        runs = [d for d in Path(out).iterdir() if d.is_dir()]
        if not runs:
            return {"status": f"exit {proc.returncode}: {proc.stderr.strip()[-200:]}", "wall": wall}
        plan = json.loads((runs[0] / "plan.json").read_text())
        record = json.loads((runs[0] / "run.json").read_text())
    return {
        "status": record["status"],
        "wall": wall,
        "solve_spec": record["wall_time"],
        "compile": plan["solver"]["compile_time"],
        "ipopt": _ipopt_time(plan),
        "iterations": plan["solver"]["iterations"],
        "worst": {k: v["value"] for k, v in plan["margins"]["worst"].items()},
    }


def baseline_process(numbers: Path) -> dict:
    """The hand-written Opti model in a fresh process (it imports only casadi and numpy)."""
    start = time.perf_counter()
    proc = subprocess.run([sys.executable, str(BASELINE), str(numbers)], capture_output=True, text=True, cwd=ROOT)
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        return {"status": f"crashed: {proc.stderr.strip()[-200:]}", "wall": wall}
    return {**json.loads(proc.stdout.strip().splitlines()[-1]), "wall": wall}


def child(path: Path, repeats: int) -> dict:
    """`in_process(path, repeats)` in a fresh interpreter; its JSON."""
    proc = subprocess.run([sys.executable, __file__, "--child", str(path), str(repeats)], capture_output=True, text=True, cwd=ROOT)
    if proc.returncode != 0:
        return {"status": f"crashed: {proc.stderr.strip().splitlines()[-1:]}"}
    return json.loads(proc.stdout.strip().splitlines()[-1])


def in_process(path: str, repeats: int) -> dict:
    """Child: solve_spec `repeats` times in one process (a batch worker); times of every solve."""
    from pivotspec.api import solve_spec
    from pivotspec.spec import load_spec

    spec = load_spec(path)
    out = []
    for _ in range(repeats):
        start = time.perf_counter()
        plan = solve_spec(spec).plan.model_dump(mode="json")
        out.append({
            "status": plan["status"], "wall": time.perf_counter() - start, "compile": plan["solver"]["compile_time"],
            "solve": plan["solver"]["solve_time"], "ipopt": _ipopt_time(plan), "iterations": plan["solver"]["iterations"],
            "objective": plan["mpec"]["objective"], "worst": {k: v["value"] for k, v in plan["margins"]["worst"].items()},
        })  # fmt: skip
    return {"runs": out}


def _median(rows: list[dict], key: str) -> float | None:
    values = [r[key] for r in rows if isinstance(r.get(key), (int, float))]
    return statistics.median(values) if values else None


def fmt(x, digits=3) -> str:
    return "-" if x is None else f"{x:.{digits}g}" if isinstance(x, float) else str(x)


def table(header, rows) -> list[str]:
    line = lambda cells: "| " + " | ".join(str(c) for c in cells) + " |"  # noqa: E731
    return [line(header), line(["---"] * len(header)), *(line(r) for r in rows)]


def shipped(specs: list[Path], runs: int) -> tuple[list[str], dict]:
    """Per spec: whole process without and with the check, the split, and the ratio to the baseline
    (bilevel-mass specs, whose hand-written model the baseline is), alternating in every round."""
    rows, detail = [], {}
    for path in specs:
        base = None
        if path.stem.endswith("bilevel-mass"):
            numbers = Path(tempfile.mkstemp(suffix=".json")[1])
            numbers.write_text(json.dumps(_numbers(path)))
        ours, checked, base_runs = [], [], []
        for _ in range(runs if path.stem == TARGET else 1):
            ours.append(whole_process(path, check=False))
            if path.stem.endswith("bilevel-mass"):
                base_runs.append(baseline_process(numbers))
            checked.append(whole_process(path, check=True))
        if base_runs:
            numbers.unlink()
            base = {k: _median(base_runs, k) for k in ("wall", "time", "ipopt_time", "iterations", "t_plus", "t_minus")}
            base["status"] = base_runs[-1]["status"]
        m = {k: _median(ours, k) for k in ("wall", "solve_spec", "compile", "ipopt", "iterations")}
        wall_check = _median(checked, "wall")
        rest = m["solve_spec"] - m["compile"] - m["ipopt"]
        startup = m["wall"] - m["solve_spec"]
        ratio = f"{m['wall'] / base['wall']:.2f} / {wall_check / base['wall']:.2f}" if base else "-"
        rows.append([path.stem, ours[-1]["status"], checked[-1]["status"], fmt(m["iterations"]), fmt(m["wall"]), fmt(wall_check),
                     fmt(startup), fmt(m["compile"]), fmt(m["ipopt"]), fmt(rest), fmt(wall_check - m["wall"]),
                     fmt(base["wall"]) if base else "-", ratio])  # fmt: skip
        detail[path.stem] = {"ours": ours[-1], "baseline": base}
        print(" | ".join(rows[-1]), flush=True)
    header = ["spec", "status", "checked", "IPOPT it", "wall --no-check", "wall with check", "import+load+write",
              "compile", "IPOPT", "start, certify, plan", "check", "baseline wall", "ratio no-check / check"]  # fmt: skip
    return table(header, rows), detail


def _numbers(path: Path) -> dict:
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import opti_baseline

    return opti_baseline.problem_numbers(str(path))


def margins_vs_baseline(detail: dict) -> list[str]:
    rows = []
    for stem, d in detail.items():
        if d["baseline"]:
            ours = d["ours"]["worst"]
            b = d["baseline"]
            rows.append([stem, f"{ours['eps_plus']:.9f}", f"{b['t_plus']:.9f}", f"{abs(ours['eps_plus'] - b['t_plus']):.1e}",
                         f"{ours['eps_minus']:.9f}", f"{b['t_minus']:.9f}", f"{abs(ours['eps_minus'] - b['t_minus']):.1e}",
                         fmt(b["iterations"]), fmt(b["ipopt_time"])])  # fmt: skip
    return table(["spec", "pivotspec eps+*", "baseline t+", "|diff|", "pivotspec eps-*", "baseline t-", "|diff|", "baseline it", "baseline IPOPT s"], rows)


def reformulations(specs: list[Path]) -> list[str]:
    """kkt vs aligned on every bilevel spec: status, iterations, compile + IPOPT, worst cases."""
    rows = []
    for path in [p for p in specs if "bilevel" in p.stem]:
        cells = [path.stem]
        primary = ("eps_plus", "eps_minus") if path.stem.endswith("mass") else ("r_plus", "r_minus")
        for reform in ("kkt", "aligned"):
            variant = spec_variant(path, reformulation=reform)
            r = child(variant, 1).get("runs", [{}])[0]
            variant.unlink()
            worst = r.get("worst", {})
            cells += [r.get("status", "crashed"), fmt(r.get("iterations")), fmt(r.get("wall")), fmt(r.get("ipopt")),
                      ", ".join(f"{worst.get(n, float('nan')):.9g}" for n in primary)]  # fmt: skip
        rows.append(cells)
        print(" | ".join(cells), flush=True)
    return table(["spec", "kkt", "it", "solve_spec s", "IPOPT s", "worst (+, -)", "aligned", "it", "solve_spec s", "IPOPT s", "worst (+, -)"], rows)


def horizons(ns: tuple[int, ...]) -> list[str]:
    """gear-1 bilevel-mass (default and aligned) at horizon N, in-process times of one solve."""
    rows = []
    path = ROOT / "specs" / f"{TARGET}.yaml"
    for n in ns:
        cells = [n]
        for reform in (None, "aligned"):
            variant = spec_variant(path, horizon=n, reformulation=reform)
            r = child(variant, 1).get("runs", [{}])[0]
            variant.unlink()
            cells += [r.get("status", "crashed"), fmt(r.get("iterations")), fmt(r.get("compile")), fmt(r.get("ipopt")), fmt(r.get("wall"))]
        rows.append(cells)
        print(" | ".join(map(str, cells)), flush=True)
    return table(["N", "default", "it", "compile", "IPOPT", "solve_spec", "aligned", "it", "compile", "IPOPT", "solve_spec"], rows)


def warm(repeats: int) -> list[str]:
    """A batch worker's view: the same spec solved again in a warm process."""
    rows = []
    for reform in (None, "aligned"):
        variant = spec_variant(ROOT / "specs" / f"{TARGET}.yaml", reformulation=reform)
        runs = child(variant, repeats).get("runs", [])[1:]  # the first solve pays the imports' first calls
        variant.unlink()
        cs = _median([{"v": r["compile"] + r["solve"]} for r in runs], "v")
        ipopt, wall = _median(runs, "ipopt"), _median(runs, "wall")
        rows.append([reform or "default (kkt)", runs[-1]["status"] if runs else "crashed", fmt(cs), fmt(wall), fmt(ipopt), fmt(cs / ipopt), fmt(wall / ipopt)])
        print(" | ".join(rows[-1]), flush=True)
    return table(["gear1-bilevel-mass", "status", "compile+solve", "solve_spec wall", "inside IPOPT", "compile+solve / IPOPT", "wall / IPOPT"], rows)


def python_speed() -> float:
    """Seconds this machine takes for 10^7 pure-Python additions: a yardstick between runs made on
    machines of different speed (absolute times scale with it, ratios should not)."""
    start = time.perf_counter()
    total = 0
    for i in range(10**7):
        total += i
    return time.perf_counter() - start


def main(write: bool, quick: bool, runs: int) -> None:
    specs = [ROOT / "specs" / f"{TARGET}.yaml"] if quick else SPECS
    load = os.getloadavg()
    speed = python_speed()
    lines = [
        "# Solve benchmark",
        "",
        f"Made by `{' '.join(['.venv/bin/python', 'benchmarks/solve_bench.py', *sys.argv[1:]])}` on "
        f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}; "
        f"load average at the start {load[0]:.1f}; 10^7 pure-Python additions took {speed:.2f} s "
        "(other processes share the cores: compare ratios from the same run, not absolute times). "
        "Times in s; the target spec's are medians of "
        f"{runs} alternating rounds, the other specs' one round.",
        "",
        "## Shipped specs: whole process, split, and the ratio to the hand-written baseline",
        "",
        "`wall` is `pivotspec compile-solve SPEC --no-figures [--no-check]` as a process; "
        "import+load+write = wall - the solve (Python start, imports, spec, run directory); compile = "
        "Pyomo model, NL, CasADi of both stages; IPOPT = inside the solver calls; check = wall with "
        "check - wall without. Baseline: benchmarks/opti_baseline.py as a process (bilevel-mass specs).",
        "",
    ]
    body, detail = shipped(specs, runs)
    lines += body
    lines += ["", "### Worst-case margins [N]: pivotspec's plan vs the baseline's t", ""] + margins_vs_baseline(detail)
    lines += ["", "## Warm process (batch worker): compile + solve vs the time inside IPOPT", ""] + warm(4 if quick else 6)
    lines += ["", "## Horizon scaling, gear1-bilevel-mass (K = 1..N), one solve per cell", ""] + horizons((15, 60, 240) if quick else HORIZONS)
    if not quick:
        lines += ["", "## kkt vs aligned on the bilevel specs (one in-process solve each)", ""] + reformulations(SPECS)
    text = "\n".join(lines) + "\n"
    print(text)
    if write:
        _write(ROOT / "docs" / "solve-benchmark.md", text)


#: the hand-written part of docs/solve-benchmark.md starts here; --write keeps it
NOTES = "## What the numbers say"


def _write(target: Path, tables: str) -> None:
    """Replace the tables of `target`, keep its hand-written notes, atomically."""
    old = target.read_text() if target.exists() else ""
    notes = old[old.index(NOTES):] if NOTES in old else ""
    tmp = target.with_suffix(".tmp")
    tmp.write_text(tables + ("\n" + notes if notes else ""))
    tmp.replace(target)


def _args() -> "argparse.Namespace":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--write", action="store_true", help="also write docs/solve-benchmark.md")
    ap.add_argument("--quick", action="store_true", help="gear1-bilevel-mass only, N = 15, 60, 240")
    ap.add_argument("--runs", type=int, default=3, help="alternating rounds of the target spec (median)")
    return ap.parse_args()


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--child":  # one warm in-process solve, as a child process
        print(json.dumps(in_process(sys.argv[2], int(sys.argv[3]))))
    else:
        args = _args()
        main(args.write, args.quick, args.runs)
