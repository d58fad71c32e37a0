"""Compile-solve benchmark: whole processes against the fair hand-written baseline, horizon scaling,
kkt vs aligned, and a warm in-process re-solve.

    .venv/bin/python benchmarks/solve_bench.py                   # print the tables (full run)
    .venv/bin/python benchmarks/solve_bench.py --write           # also write docs/solve-benchmark.md
    .venv/bin/python benchmarks/solve_bench.py --quick           # gear1-bilevel-mass only, N = 15, 60, 240
    .venv/bin/python benchmarks/solve_bench.py --runs 5          # rounds of the target spec (default 3)
    .venv/bin/python benchmarks/solve_bench.py --targets --runs 5 --write   # only the targets section (issue 25)

Compared against: benchmarks/opti_baseline.py, the same problem pivotspec's default pipeline solves,
written by hand with CasADi's Opti: the bilevel problem (17) with aligned lower levels from the
quasi-static sweep (eps 1e-1 .. 1e-10), then the selection problem of docs/selection.md by the
spec's rule (default `margins`: a margin variable per knot and side, at least the held worst case;
or `effort`: the held rows and (13a); eps 1e-4 .. 1e-10, tol 1e-11), the implicit finger pairing and
the pivoting profile's IPOPT options; run as its own process alternating with pivotspec's in the same session.
Every pivotspec figure is a whole process as a user runs it: `pivotspec compile-solve SPEC --no-check --no-figures`
and the same with the check; the split comes from the run's plan.json (compile = Pyomo model, NL, CasADi, both
stages; IPOPT = time inside the solver calls) and run.json (wall of the solve). The target spec (gear1-bilevel-mass)
gets `--runs` alternating rounds (medians), every other spec one round, so that the full run stays
under 10 minutes on an idle 2-core machine.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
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


def whole_process(spec: Path, check: bool, profile: str | None = None) -> dict:
    """`pivotspec compile-solve` in a fresh process: its wall and the split from its run directory."""
    with tempfile.TemporaryDirectory(prefix="pivotspec-bench-") as out:
        cmd = [PIVOTSPEC, "compile-solve", str(spec), "--no-figures", "-o", out] + ([] if check else ["--no-check"])
        cmd += ["--profile", profile] if profile else []
        start = time.perf_counter()
        proc = subprocess.run(cmd, check=False, capture_output=True, text=True, cwd=ROOT)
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
        "stages": [_stage_split(st) for st in plan["solver"]["stages"]],
        "knots": plan["knots"],
        "selection": plan.get("selection"),
        "verdict": record.get("verdict"),
    }


def _stage_split(stage: dict) -> dict:
    """One solver stage of plan.json: its name, iterations, compile time and time inside IPOPT."""
    return {"stage": stage["stage"], "iterations": stage["iterations"], "compile": stage["compile_time"],
            "ipopt": sum(h["time"] for h in stage["history"])}  # fmt: skip


def baseline_process(numbers: Path) -> dict:
    """The hand-written Opti model in a fresh process (it imports only casadi and numpy)."""
    start = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, str(BASELINE), str(numbers)], check=False, capture_output=True, text=True, cwd=ROOT
    )
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        return {"status": f"crashed: {proc.stderr.strip()[-200:]}", "wall": wall}
    return {**json.loads(proc.stdout.strip().splitlines()[-1]), "wall": wall}


def baseline_plan(spec: Path, numbers: Path, out: Path) -> dict:
    """Un-timed: the baseline's selected plan as a plan.json (its --out and --plan steps), checked by
    `pivotspec check` in its own process; the plan and the check's verdict."""
    solution, plan = out / "baseline-solution.json", out / "baseline-plan.json"
    subprocess.run(
        [sys.executable, str(BASELINE), str(numbers), "--out", str(solution)], capture_output=True, check=True, cwd=ROOT
    )
    subprocess.run(
        [sys.executable, str(BASELINE), "--plan", str(spec), str(solution), str(plan)],
        capture_output=True,
        check=True,
        cwd=ROOT,
    )
    proc = subprocess.run(
        [PIVOTSPEC, "check", str(plan), "-o", str(out / "baseline-certificate.json")],
        check=False,
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    verdict = (proc.stdout.strip().splitlines() or ["?"])[-2 if "wrote" in proc.stdout else -1]
    return {"plan": json.loads(plan.read_text()), "check_exit": proc.returncode, "check": verdict}


def knot_distance(a: dict, b: dict, last: int | None = None) -> dict:
    """Largest per-knot distance of two plans' knots (plan.json form) over knots [0, last): theta [rad],
    p_y [mm], f_nP, f_tP [N]."""
    import numpy as np

    scale = {"theta": 1.0, "p_y": 1e3, "f_nP": 1.0, "f_tP": 1.0}
    return {f: float(np.max(np.abs(np.asarray(a[f][:last]) - np.asarray(b[f][:last])))) * s for f, s in scale.items()}


def fmt_distance(d: dict) -> str:
    return f"{d['theta']:.2g} rad / {d['p_y']:.2g} mm / {d['f_nP']:.2g} N"


def child(path: Path, repeats: int) -> dict:
    """`in_process(path, repeats)` in a fresh interpreter; its JSON."""
    proc = subprocess.run(
        [sys.executable, __file__, "--child", str(path), str(repeats)],
        check=False,
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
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
        out.append(
            {
                "status": plan["status"],
                "wall": time.perf_counter() - start,
                "compile": plan["solver"]["compile_time"],
                "solve": plan["solver"]["solve_time"],
                "ipopt": _ipopt_time(plan),
                "iterations": plan["solver"]["iterations"],
                "objective": plan["mpec"]["objective"],
                "worst": {k: v["value"] for k, v in plan["margins"]["worst"].items()},
            }
        )
    return {"runs": out}


def targets_child() -> dict:
    """Child: the in-process figures of the targets (issue 25): a 1e-9 relative change of gear 1's
    mass, kkt against aligned, and the worst margins of every shipped spec as solve_spec plans them."""
    sys.path.insert(0, str(ROOT / "tests" / "compile"))
    from canonical_support import moved, plan_arrays

    from pivotspec.api import solve_spec
    from pivotspec.pipeline.multistart import score
    from pivotspec.spec import load_spec

    def variant(spec, section, field, value):
        data = spec.model_dump()
        data[section][field] = value(data[section][field])
        return type(spec).model_validate(data)

    spec = load_spec(ROOT / "specs" / f"{TARGET}.yaml")
    plans = {path.stem: solve_spec(load_spec(path)).plan for path in SPECS}
    plan = plans[TARGET]
    heavier = solve_spec(variant(spec, "object", "mass", lambda m: m * (1 + 1e-9))).plan
    aligned = solve_spec(variant(spec, "robustness", "reformulation", lambda _: "aligned")).plan
    knots = lambda p: p.knots.model_dump(mode="json")
    return {
        "mass": {
            "moved": moved(plan_arrays(plan), plan_arrays(heavier)),
            "distance": knot_distance(knots(plan), knots(heavier)),
            "status": [plan.selection.status, heavier.selection.status],
        },
        "aligned": {
            "moved": moved(plan_arrays(plan), plan_arrays(aligned)),
            "distance": knot_distance(knots(plan), knots(aligned)),
            "values": [plan.selection.value, aligned.selection.value],
            "status": [plan.selection.status, aligned.selection.status],
            "primary": [plan.selection.primary, aligned.selection.primary],
        },
        "worst": {
            stem: {
                "status": p.status,
                "uncertainty": p.spec["robustness"]["uncertainty"],
                "score": score(p),
                "worst": {k: v.value for k, v in p.margins.worst.items()},
            }
            for stem, p in plans.items()
        },
    }


def reference_worst(revision: str = "a21b64a") -> dict:
    """The worst margins of the reference plans at `revision` (tests/data/reference-margins.json)."""
    text = subprocess.run(
        ["git", "show", f"{revision}:tests/data/reference-margins.json"],
        capture_output=True,
        text=True,
        check=True,
        cwd=ROOT,
    ).stdout
    return {
        stem: {**{k: v["value"] for k, v in ref["margins"]["worst"].items()}, "score": ref["score"]}
        for stem, ref in json.loads(text).items()
    }


def _median(rows: list[dict], key: str) -> float | None:
    values = [r[key] for r in rows if isinstance(r.get(key), (int, float))]
    return statistics.median(values) if values else None


def fmt(x, digits=3) -> str:
    return "-" if x is None else f"{x:.{digits}g}" if isinstance(x, float) else str(x)


def table(header, rows) -> list[str]:
    line = lambda cells: "| " + " | ".join(str(c) for c in cells) + " |"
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
        rows.append(
            [
                path.stem,
                ours[-1]["status"],
                checked[-1]["status"],
                fmt(m["iterations"]),
                fmt(m["wall"]),
                fmt(wall_check),
                fmt(startup),
                fmt(m["compile"]),
                fmt(m["ipopt"]),
                fmt(rest),
                fmt(wall_check - m["wall"]),
                fmt(base["wall"]) if base else "-",
                ratio,
            ]
        )
        detail[path.stem] = {"ours": ours[-1], "baseline": base}
        print(" | ".join(rows[-1]), flush=True)
    header = [
        "spec",
        "status",
        "checked",
        "IPOPT it",
        "wall --no-check",
        "wall with check",
        "import+load+write",
        "compile",
        "IPOPT",
        "start, certify, plan",
        "check",
        "baseline wall",
        "ratio no-check / check",
    ]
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
            rows.append(
                [
                    stem,
                    f"{ours['eps_plus']:.9f}",
                    f"{b['t_plus']:.9f}",
                    f"{abs(ours['eps_plus'] - b['t_plus']):.1e}",
                    f"{ours['eps_minus']:.9f}",
                    f"{b['t_minus']:.9f}",
                    f"{abs(ours['eps_minus'] - b['t_minus']):.1e}",
                    fmt(b["iterations"]),
                    fmt(b["ipopt_time"]),
                ]
            )
    return table(
        [
            "spec",
            "pivotspec eps+*",
            "baseline t+",
            "|diff|",
            "pivotspec eps-*",
            "baseline t-",
            "|diff|",
            "baseline it",
            "baseline IPOPT s",
        ],
        rows,
    )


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
    return table(
        [
            "spec",
            "kkt",
            "it",
            "solve_spec s",
            "IPOPT s",
            "worst (+, -)",
            "aligned",
            "it",
            "solve_spec s",
            "IPOPT s",
            "worst (+, -)",
        ],
        rows,
    )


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
            cells += [
                r.get("status", "crashed"),
                fmt(r.get("iterations")),
                fmt(r.get("compile")),
                fmt(r.get("ipopt")),
                fmt(r.get("wall")),
            ]
        rows.append(cells)
        print(" | ".join(map(str, cells)), flush=True)
    return table(
        ["N", "default", "it", "compile", "IPOPT", "solve_spec", "aligned", "it", "compile", "IPOPT", "solve_spec"],
        rows,
    )


def warm(repeats: int) -> list[str]:
    """A batch worker's view: the same spec solved again in a warm process."""
    rows = []
    for reform in (None, "aligned"):
        variant = spec_variant(ROOT / "specs" / f"{TARGET}.yaml", reformulation=reform)
        runs = child(variant, repeats).get("runs", [])[1:]  # the first solve pays the imports' first calls
        variant.unlink()
        cs = _median([{"v": r["compile"] + r["solve"]} for r in runs], "v")
        ipopt, wall = _median(runs, "ipopt"), _median(runs, "wall")
        rows.append(
            [
                reform or "default (kkt)",
                runs[-1]["status"] if runs else "crashed",
                fmt(cs),
                fmt(wall),
                fmt(ipopt),
                fmt(cs / ipopt),
                fmt(wall / ipopt),
            ]
        )
        print(" | ".join(rows[-1]), flush=True)
    return table(
        [
            "gear1-bilevel-mass",
            "status",
            "compile+solve",
            "solve_spec wall",
            "inside IPOPT",
            "compile+solve / IPOPT",
            "wall / IPOPT",
        ],
        rows,
    )


#: the targets' "before" column: main at a21b64a (issue 25)
BEFORE = {"ratio": "2.1-3.3x", "check": "1.7-2.2x", "mass": "0.075 rad / 9.2 mm / 7.4 N", "aligned": "0.66 rad apart"}
#: the same targets measured with the `effort` selection rule, the default before `margins` (7 rounds)
EFFORT_RUN = {"date": "2026-12-22", "ratio": "1.23 (1.18-1.37)x", "check": "1.33 (1.02-1.63)x",
              "paper": "1.55 (1.33-1.71)x", "baseline": "2.53 (2.36-2.67) s"}  # fmt: skip
#: the margin names each uncertainty kind plans
PLANNED = {"mass": ("eps_plus", "eps_minus"), "com": ("r_plus", "r_minus"), "friction": ("delta_plus", "delta_minus")}


def _spread(values: list[float], digits: int = 3, spec: str = "g") -> str:
    """median (min-max)"""
    return f"{statistics.median(values):.{digits}{spec}} ({min(values):.{digits}{spec}}-{max(values):.{digits}{spec}})"


def targets(runs: int) -> list[str]:
    """The targets of issue 25 (canonical plans): whole processes of gear1-bilevel-mass against the
    baseline and with the check, alternating in every round (pivotspec --no-check, baseline,
    pivotspec with the check, pivotspec --profile paper --no-check); the baseline's selected plan
    against pivotspec's; a 1e-9 change of the mass; kkt against aligned; the shipped specs' worst
    margins against the reference plans of a21b64a."""
    path = ROOT / "specs" / f"{TARGET}.yaml"
    out = Path(tempfile.mkdtemp(prefix="pivotspec-targets-"))
    numbers = out / "numbers.json"
    numbers.write_text(json.dumps(nums := _numbers(path)))
    rule = nums["selection"]  # the spec's rule: pivotspec's and the baseline's selection
    ours, base, checked, paper = [], [], [], []
    for i in range(runs):
        ours.append(whole_process(path, check=False))
        base.append(baseline_process(numbers))
        checked.append(whole_process(path, check=True))
        paper.append(whole_process(path, check=False, profile="paper"))
        print(f"round {i + 1}: --no-check {ours[-1]['wall']:.2f} s, baseline {base[-1]['wall']:.2f} s, with check "
              f"{checked[-1]['wall']:.2f} s, paper {paper[-1]['wall']:.2f} s", flush=True)  # fmt: skip
    ratio = [a["wall"] / b["wall"] for a, b in zip(ours, base)]
    share = [c["wall"] / a["wall"] for a, c in zip(ours, checked)]
    paper_ratio = [c["wall"] / b["wall"] for c, b in zip(paper, base)]
    mine = checked[-1]
    bplan = baseline_plan(path, numbers, out)
    shutil.rmtree(out, ignore_errors=True)
    to_baseline = knot_distance(mine["knots"], bplan["plan"]["knots"])
    # knot N's finger force is outside (13a) (k < N) and both its mass margins are capped: a flat direction
    to_baseline_inner = knot_distance(mine["knots"], bplan["plan"]["knots"], last=-1)
    values = (mine["selection"]["value"], bplan["plan"]["selection"]["value"])
    rules = (mine["selection"]["rule"], bplan["plan"]["selection"]["rule"])
    assert rules == (rule, rule), (
        f"pivotspec selected by {rules[0]}, the baseline by {rules[1]}, the spec asks for {rule}"
    )
    proc = subprocess.run(
        [sys.executable, __file__, "--child-targets"], check=False, capture_output=True, text=True, cwd=ROOT
    )
    t = json.loads(proc.stdout.strip().splitlines()[-1])
    mass_field = max(t["mass"]["moved"], key=t["mass"]["moved"].get)
    al_field = max(t["aligned"]["moved"], key=t["aligned"]["moved"].get)
    same_optimum = max(t["aligned"]["moved"].values()) <= 1.0
    wall = lambda rows: _spread([r["wall"] for r in rows])
    rows = [
        [
            "gear1-bilevel-mass `compile-solve --no-check`, whole process / baseline whole process",
            BEFORE["ratio"],
            f"{_spread(ratio, 2, 'f')}x ({wall(ours)} s / {wall(base)} s)",
            "<= 1.5x",
            "yes" if statistics.median(ratio) <= 1.5 else "no",
        ],
        [
            "the check's share: wall with check / wall without",
            BEFORE["check"],
            f"{_spread(share, 2, 'f')}x ({wall(checked)} s / {wall(ours)} s)",
            "<= 1.3x",
            "yes" if statistics.median(share) <= 1.3 else "no",
        ],
        [
            (
                "a 1e-9 relative change of the mass: largest per-knot change (gear1-bilevel-mass), in units of 1e-6 "
                "x (1 + max |q|)"
            ),
            BEFORE["mass"],
            f"{t['mass']['moved'][mass_field]:.2g} ({mass_field}); {fmt_distance(t['mass']['distance'])}",
            "<= 1",
            "yes" if t["mass"]["moved"][mass_field] <= 1 else "no",
        ],
        [
            "kkt against aligned: per-knot distance of the selected plans; their selection values",
            BEFORE["aligned"],
            (
                f"{fmt_distance(t['aligned']['distance'])} ({t['aligned']['moved'][al_field]:.2g} of the 1e-6 "
                f"scale, {al_field}); "
                f"{t['aligned']['values'][0]:.10g} / {t['aligned']['values'][1]:.10g}"
            ),
            "same plan (<= 1 of the scale)",
            "yes" if same_optimum else "no",
        ],
        [
            f"the baseline's selected plan against pivotspec's: per-knot distance; selection values ({rule} criterion)",
            "-",
            (
                f"{fmt_distance(to_baseline)} (knots 0..N-1: {fmt_distance(to_baseline_inner)}); "
                f"{values[0]:.10g} / {values[1]:.10g}; "
                f"`pivotspec check`: {bplan['check']} (exit {bplan['check_exit']})"
            ),
            "the same optimum",
            "yes (criterion equal to 1e-6)"
            if abs(values[1] - values[0]) <= 1e-6 * abs(values[0])
            else "no: other optimum, no ratio",
        ],
        [
            "`compile-solve --profile paper --no-check` (benchmark, bilevel, selection) / baseline",
            "-",
            f"{_spread(paper_ratio, 2, 'f')}x ({wall(paper)} s)",
            "-",
            "-",
        ],
    ]
    ref, worst = reference_worst(), t["worst"]
    mrows = []
    for stem in sorted(worst):
        new, old, kind = worst[stem]["worst"], ref.get(stem, {}), worst[stem]["uncertainty"]
        names = PLANNED.get(kind, ("eps_plus", "eps_minus", "r_plus", "r_minus", "delta_plus", "delta_minus"))
        rel = {
            n: (new[n] - old[n]) / max(abs(old[n]), 1e-300)
            for n in names
            if new.get(n) is not None and old.get(n) is not None
        }
        largest = max(rel.values(), key=abs)
        if abs(largest) <= 1e-6:
            verdict = "equal to 1e-6"
        elif kind == "none":  # the benchmark plans (13a): its margins are measured, not optimised
            verdict = f"moved ({max(rel, key=lambda n: abs(rel[n]))}; not planned)"
        else:
            verdict = "worse" if min(rel.values()) < -1e-6 else "better"
        s_old, s_new = old.get("score"), worst[stem]["score"]
        s_rel = "-" if s_old is None or s_new is None else f"{(s_new - s_old) / abs(s_old):.1e}"
        mrows.append(
            [
                stem,
                kind,
                ", ".join(f"{old[n]:.9g}" for n in names[:2]),
                ", ".join(f"{new[n]:.9g}" for n in names[:2]),
                f"{largest:.1e}",
                s_rel,
                verdict,
            ]
        )

    # where the time goes (medians over the rounds)
    def med(rows, f):
        return statistics.median(f(r) for r in rows)

    stage = lambda r, name, key: next((s[key] for s in r.get("stages", []) if s["stage"] == name), 0.0)
    bstage = lambda r, name, key: r["stages"][name][key]
    split = [
        [
            "process start, imports, spec, run directory (wall - solve)",
            fmt(med(ours, lambda r: r["wall"] - r["solve_spec"])),
            fmt(med(base, lambda r: r["wall"] - r["time"])) + " (Python, casadi, numpy, the JSON)",
        ],
        [
            "primary: compile (Pyomo, NL, CasADi) / Opti build",
            fmt(med(ours, lambda r: stage(r, "bilevel", "compile"))),
            fmt(med(base, lambda r: bstage(r, "primary", "build_time"))),
        ],
        [
            "primary: inside IPOPT (iterations)",
            (
                f"{fmt(med(ours, lambda r: stage(r, 'bilevel', 'ipopt')))} "
                f"({med(ours, lambda r: stage(r, 'bilevel', 'iterations')):.0f})"
            ),
            (
                f"{fmt(med(base, lambda r: bstage(r, 'primary', 'ipopt_time')))} "
                f"({med(base, lambda r: bstage(r, 'primary', 'iterations')):.0f})"
            ),
        ],
        [
            "selection: compile / Opti build",
            fmt(med(ours, lambda r: stage(r, "selection", "compile"))),
            fmt(med(base, lambda r: bstage(r, "selection", "build_time"))),
        ],
        [
            "selection: inside IPOPT (iterations)",
            (
                f"{fmt(med(ours, lambda r: stage(r, 'selection', 'ipopt')))} "
                f"({med(ours, lambda r: stage(r, 'selection', 'iterations')):.0f})"
            ),
            (
                f"{fmt(med(base, lambda r: bstage(r, 'selection', 'ipopt_time')))} "
                f"({med(base, lambda r: bstage(r, 'selection', 'iterations')):.0f})"
            ),
        ],
        [
            "the rest of the solve (sweep, start values, certify, plan / nlpsol set-up, Opti's value copies)",
            fmt(med(ours, lambda r: r["solve_spec"] - sum(s["compile"] + s["ipopt"] for s in r["stages"]))),
            fmt(med(base, lambda r: r["time"] - sum(s["build_time"] + s["ipopt_time"] for s in r["stages"].values()))),
        ],
        ["whole process", fmt(med(ours, lambda r: r["wall"])), fmt(med(base, lambda r: r["wall"]))],
    ]
    lines = [f"Selection rule `{rule}` (the spec's, `robustness.selection`; the baseline selects by the same rule)."]
    lines += ["", *table(["figure", "before (main a21b64a)", "now: median (min-max)", "target", "met"], rows)]
    if rule != "effort":
        e = EFFORT_RUN
        lines += [
            "",
            (
                f"With the effort rule, {e['date']} earlier run (7 rounds): `--no-check` / baseline {e['ratio']}, "
                f"the check's share {e['check']}, `--profile paper` / baseline {e['paper']} (baseline {e['baseline']})."
            ),
        ]
    lines += [
        "",
        (
            "Worst-case margins of the 12 shipped specs: the reference plans of a21b64a "
            "(tests/data/reference-margins.json "
            "there) against `solve_spec` now (the planned pair; a benchmark spec plans none: all six compared, "
            "eps shown); "
            "largest relative change (new - old) / old of those margins, and of the objective the starts are ranked by "
            "(t+ + alpha t-; for a benchmark -(13a)):"
        ),
        "",
    ]
    lines += table(
        [
            "spec",
            "planned",
            "a21b64a worst (+, -)",
            "now worst (+, -)",
            "largest rel. change",
            "objective rel. change",
            "verdict",
        ],
        mrows,
    )
    lines += [
        "",
        f"Where the time goes, gear1-bilevel-mass --no-check against the baseline (s, medians of the {runs} rounds):",
        "",
    ]
    lines += table(["part", "pivotspec", "baseline"], split)
    print("\n".join(lines), flush=True)
    return lines


def python_speed() -> float:
    """Seconds this machine takes for 10^7 pure-Python additions: a yardstick between runs made on
    machines of different speed (absolute times scale with it, ratios should not)."""
    start = time.perf_counter()
    total = 0
    for i in range(10**7):
        total += i
    return time.perf_counter() - start


def _header(runs: int, what: str) -> str:
    load = os.getloadavg()
    speed = python_speed()
    return (
        f"Made by `{' '.join(['.venv/bin/python', 'benchmarks/solve_bench.py', *sys.argv[1:]])}` on "
        f"{time.strftime('%Y-%m-%d', time.gmtime())}, {platform.machine()}, {os.cpu_count()} cores, Python "
        f"{platform.python_version()}; "
        f"load average at the start {load[0]:.1f}; 10^7 pure-Python additions took {speed:.2f} s "
        "(other processes share the cores: compare ratios from the same run, not absolute times). "
        f"Times in s; {what}."
    )


def targets_section(runs: int) -> list[str]:
    """The section "Canonical plans: the targets (issue 25)", between its markers."""
    head = _header(
        runs,
        f"whole processes as a user runs them, {runs} rounds, each round pivotspec `--no-check`, the baseline, "
        "pivotspec with the check and `--profile paper` in turn; ratios pair by pair",
    )
    return [TARGETS_BEGIN, TARGETS_TITLE, "", head, "", *targets(runs), TARGETS_END]


def main(write: bool, quick: bool, runs: int, only_targets: bool = False) -> None:
    if only_targets:
        section = "\n".join(targets_section(runs)) + "\n"
        print(section)
        if write:
            _write_targets(ROOT / "docs" / "solve-benchmark.md", section)
        return
    specs = [ROOT / "specs" / f"{TARGET}.yaml"] if quick else SPECS
    lines = [
        "# Solve benchmark",
        "",
        *targets_section(runs),
        "",
        _header(runs, f"the target spec's are medians of {runs} alternating rounds, the other specs' one round"),
        "",
        "## Shipped specs: whole process, split, and the ratio to the hand-written baseline",
        "",
        (
            "`wall` is `pivotspec compile-solve SPEC --no-figures [--no-check]` as a process; "
            "import+load+write = wall - the solve (Python start, imports, spec, run directory); compile = "
            "Pyomo model, NL, CasADi of every stage (bilevel, selection); IPOPT = inside the solver calls; check "
            "= wall with "
            "check - wall without. Baseline: benchmarks/opti_baseline.py as a process (bilevel-mass specs)."
        ),
        "",
    ]
    body, detail = shipped(specs, runs)
    lines += body
    lines += ["", "### Worst-case margins [N]: pivotspec's plan vs the baseline's t", ""] + margins_vs_baseline(detail)
    lines += ["", "## Warm process (batch worker): compile + solve vs the time inside IPOPT", ""] + warm(
        4 if quick else 6
    )
    lines += ["", "## Horizon scaling, gear1-bilevel-mass (K = 1..N), one solve per cell", ""] + horizons(
        (15, 60, 240) if quick else HORIZONS
    )
    if not quick:
        lines += ["", "## kkt vs aligned on the bilevel specs (one in-process solve each)", ""] + reformulations(SPECS)
    text = "\n".join(lines) + "\n"
    print(text)
    if write:
        _write(ROOT / "docs" / "solve-benchmark.md", text)


TARGETS_TITLE = "## Canonical plans: the targets (issue 25)"
TARGETS_BEGIN, TARGETS_END = "<!-- targets: written by benchmarks/solve_bench.py -->", "<!-- /targets -->"
#: the hand-written notes under the targets' tables: both writers keep them
TARGET_NOTES_BEGIN, TARGET_NOTES_END = (
    "<!-- targets notes: hand-written, kept by --write -->",
    "<!-- /targets notes -->",
)


def _target_notes(old: str) -> str:
    if TARGET_NOTES_BEGIN not in old:
        return ""
    return old[old.index(TARGET_NOTES_BEGIN) : old.index(TARGET_NOTES_END) + len(TARGET_NOTES_END)] + "\n"


def _write_targets(target: Path, section: str) -> None:
    """Replace the targets section of `target` (or put it under the title), keep the rest, atomically."""
    old = target.read_text()
    if TARGETS_BEGIN in old:
        a, b = old.index(TARGETS_BEGIN), old.index(TARGETS_END) + len(TARGETS_END) + 1
        new = old[:a] + section + old[b:]
    else:
        title, _, rest = old.partition("\n\n")
        new = title + "\n\n" + section + "\n" + rest
    tmp = target.with_suffix(".tmp")
    tmp.write_text(new)
    tmp.replace(target)


#: the hand-written part of docs/solve-benchmark.md starts here; --write keeps it
NOTES = "## What the numbers say"


def _write(target: Path, tables: str) -> None:
    """Replace the tables of `target`, keep its hand-written notes, atomically."""
    old = target.read_text() if target.exists() else ""
    notes = old[old.index(NOTES) :] if NOTES in old else ""
    if TARGETS_END in tables and (kept := _target_notes(old)):
        cut = tables.index(TARGETS_END) + len(TARGETS_END) + 1
        tables = tables[:cut] + "\n" + kept + tables[cut:]
    tmp = target.with_suffix(".tmp")
    tmp.write_text(tables + ("\n" + notes if notes else ""))
    tmp.replace(target)


def _args() -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--write", action="store_true", help="also write docs/solve-benchmark.md")
    ap.add_argument("--quick", action="store_true", help="gear1-bilevel-mass only, N = 15, 60, 240")
    ap.add_argument("--runs", type=int, default=3, help="alternating rounds of the target spec (median)")
    ap.add_argument(
        "--targets",
        action="store_true",
        help="only the targets section (issue 25); --write replaces it in docs/solve-benchmark.md",
    )
    return ap.parse_args()


if __name__ == "__main__":
    if sys.argv[1:2] == ["--child-targets"]:  # the targets' in-process solves, as a child process
        print(json.dumps(targets_child()))
    elif len(sys.argv) > 2 and sys.argv[1] == "--child":  # one warm in-process solve, as a child process
        print(json.dumps(in_process(sys.argv[2], int(sys.argv[3]))))
    else:
        args = _args()
        main(args.write, args.quick, args.runs, args.targets)
