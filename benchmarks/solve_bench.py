"""Compile-solve benchmark over the shipped specs, horizon scaling, and a hand-written baseline.

    .venv/bin/python benchmarks/solve_bench.py            # print the tables
    .venv/bin/python benchmarks/solve_bench.py --write    # also write docs/solve-benchmark.md

Every figure comes from a fresh child process per case, so peak memory (max RSS) and import
costs are per case. Compared against: a gear-1 benchmark and bilevel-mass problem written directly
with CasADi's Opti (benchmarks/opti_baseline.py), same formulation, homotopy and IPOPT options,
run in the same session; the ratio is pivotspec's compile+solve time over the baseline's.
"""

from __future__ import annotations

import dataclasses
import json
import platform
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SPECS = sorted((ROOT / "specs").glob("*.yaml"))
HORIZONS = (15, 30, 60, 120, 240)


def _spec(path: str, horizon: int | None, reformulation: str | None):
    """The spec at `path`, optionally with another horizon or reformulation, through a spec that
    extends it (so every dependent default, omega_max and the last margin knot, follows)."""
    import tempfile

    from pivotspec.spec import load_spec

    lines = ["pivotspec: 1", f"extends: {Path(path).resolve()}"]
    lines += [f"task: {{horizon: {horizon}}}"] if horizon else []
    lines += [f"robustness: {{reformulation: {reformulation}}}"] if reformulation else []
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as fh:
        fh.write("\n".join(lines) + "\n")
    try:
        return load_spec(fh.name)
    finally:
        Path(fh.name).unlink()


def one_pivotspec(path: str, horizon: int | None, reformulation: str | None) -> dict:
    """Child: solve one spec with pivotspec; times from the solver record."""
    from pivotspec.api import solve_spec

    spec = _spec(path, horizon, reformulation)
    start = time.perf_counter()
    solved = solve_spec(spec)
    wall = time.perf_counter() - start
    rec = solved.plan.solver
    worst = solved.plan.margins.worst
    return {
        "spec": spec.name,
        "N": spec.task.horizon,
        "uncertainty": spec.robustness.uncertainty,
        "reformulation": spec.robustness.reformulation,
        "status": solved.plan.status,
        "iterations": rec["iterations"],
        "compile": rec["compile_time"],
        "solve": rec["solve_time"],
        "wall": wall,
        "objective": solved.plan.mpec["objective"],
        "worst": {k: v.value for k, v in worst.items()},
    }


def one_baseline(path: str) -> dict:
    """Child: the same spec written by hand with CasADi Opti (benchmark, then bilevel warm-started)."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import opti_baseline
    from pivotspec.model import problem_from_spec
    from pivotspec.solve import load_profile

    spec = _spec(path, None, "aligned")
    prob = problem_from_spec(spec)
    profile = load_profile(spec.solver)
    ipopt = {k: v for k, v in profile.ipopt.items()}
    schedule = profile.schedule.values() + ([0.0] if profile.schedule.polish else [])
    bench_prob = dataclasses.replace(prob, uncertainty="none")
    bench = opti_baseline.solve(bench_prob, False, ipopt, schedule)
    out = {"spec": spec.name, "status": bench["status"], "iterations": bench["iterations"], "wall": bench["time"], "objective": bench["objective"]}
    if prob.uncertainty != "none":
        bil = opti_baseline.solve(prob, True, ipopt, schedule, start=bench["values"])
        out.update(status=bil["status"], iterations=out["iterations"] + bil["iterations"], wall=out["wall"] + bil["time"], objective=bil["objective"])
    return out


def child(kind: str, *args) -> dict:
    """Run one case in a fresh interpreter and return its JSON plus peak RSS [MiB]."""
    cmd = [sys.executable, __file__, "--child", kind, *map(str, args)]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    if proc.returncode != 0:
        return {"spec": str(args[0]), "status": f"crashed: {proc.stderr.strip().splitlines()[-1:]}"}
    return json.loads(proc.stdout.strip().splitlines()[-1])


def _row(cells) -> str:
    return "| " + " | ".join(str(c) for c in cells) + " |"


def table(header, rows) -> list[str]:
    return [_row(header), _row(["---"] * len(header)), *(_row(r) for r in rows)]


def fmt(x, digits=3):
    return "-" if x is None else f"{x:.{digits}g}" if isinstance(x, float) else str(x)


def main(write: bool) -> None:
    lines = [
        "# Solve benchmark",
        "",
        f"Machine: {platform.machine()}, {platform.processor() or 'cpu'}, Python {platform.python_version()}; "
        "one fresh process per row. Times in s; compile = Pyomo -> NL -> CasADi (both stages), "
        "solve = IPOPT homotopy (both stages); wall includes the quasi-static start and plan extraction.",
        "",
        "## Shipped specs (default profile and reformulation)",
        "",
    ]
    rows = []
    for path in SPECS:
        r = child("pivotspec", path, 0, "")
        rows.append([r["spec"], r.get("reformulation", "-"), r["status"], r.get("iterations", "-"), fmt(r.get("compile")), fmt(r.get("solve")), fmt(r.get("wall")), fmt(r.get("rss_mib"), 4)])
        print(_row(rows[-1]), flush=True)
    lines += table(["spec", "reformulation", "status", "IPOPT it", "compile", "solve", "wall", "peak RSS MiB"], rows)

    lines += ["", "## Reformulations of the bilevel specs: kkt (eq. 16) vs aligned", ""]
    rows = []
    for path in [p for p in SPECS if "bilevel" in p.name]:
        cells = [path.stem]
        for reform in ("kkt", "aligned"):
            r = child("pivotspec", path, 0, reform)
            cells += [r["status"], r.get("iterations", "-"), fmt(r.get("wall")), fmt(r.get("objective"), 8)]
        rows.append(cells)
        print(_row(cells), flush=True)
    lines += table(["spec", "kkt status", "kkt it", "kkt wall", "kkt objective", "aligned status", "aligned it", "aligned wall", "aligned objective"], rows)

    lines += ["", "## Horizon scaling, gear 1 (margin knots 1..N, omega_max 3x the mean rate)", ""]
    rows = []
    for n in HORIZONS:
        cells = [n]
        for name in ("gear1-benchmark", "gear1-bilevel-mass"):
            r = child("pivotspec", ROOT / "specs" / f"{name}.yaml", n, "")
            cells += [r["status"], r.get("iterations", "-"), fmt(r.get("compile")), fmt(r.get("solve"))]
        rows.append(cells)
        print(_row(cells), flush=True)
    lines += table(["N", "benchmark status", "it", "compile", "solve", "bilevel-mass status", "it", "compile", "solve"], rows)

    lines += ["", "## Against a hand-written CasADi Opti baseline (same formulation, homotopy, IPOPT options)", ""]
    rows = []
    for name in ("gear1-benchmark", "gear1-bilevel-mass"):
        path = ROOT / "specs" / f"{name}.yaml"
        ours = child("pivotspec", path, 0, "aligned")
        default = child("pivotspec", path, 0, "")
        base = child("baseline", path)
        ours_t, default_t = (r["compile"] + r["solve"] for r in (ours, default))
        rows.append([name, ours["status"], fmt(ours_t), ours["iterations"], fmt(ours["objective"], 8), base["status"], fmt(base["wall"]), base["iterations"], fmt(base["objective"], 8), fmt(ours_t / base["wall"]), f"{default['reformulation']}: {fmt(default_t)} s, ratio {fmt(default_t / base['wall'])}"])
        print(_row(rows[-1]), flush=True)
    lines += table(["problem", "pivotspec (aligned) status", "compile+solve", "it", "objective", "Opti status", "build+solve", "it", "objective", "ratio (<= 1: pivotspec faster)", "pivotspec default"], rows)
    text = "\n".join(lines) + "\n"
    print(text)
    if write:
        (ROOT / "docs" / "solve-benchmark.md").write_text(text)


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--child":
        kind, *args = sys.argv[2:]
        if kind == "pivotspec":
            result = one_pivotspec(args[0], int(args[1]) or None, args[2] or None)
        else:
            result = one_baseline(args[0])
        result.pop("values", None)
        result["rss_mib"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        print(json.dumps(result))
    else:
        main("--write" in sys.argv)
