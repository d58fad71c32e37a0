"""Which discretization of the finger's slip law (5) to trust (issue 13 item 1): a convergence study.

    nice -n 10 .venv/bin/python benchmarks/pairing_convergence.py            # solve (resumable), print
    nice -n 10 .venv/bin/python benchmarks/pairing_convergence.py --write    # also write docs/pairing-convergence.md

Every shipped bilevel spec (4 objects x mass, CoM) is solved over the paper's total time T (the
base spec's N dt: 6 s for the gears, 1.5 s for the pegs) with N = 15, 30, 60, 120, 240 knots,
dt = T/N, with both `task.finger_pairing` values: 80 solves, each certified by `pivotspec check`'s
`certify_plan`. What stays fixed as N changes: T, hence the default omega_max = 3 (pi/2) / T; the
force limits and eps_max; and the margin set K in *time*, t_k >= T / N_paper (the paper's first
margin knot, 0.1 s; at coarse N the first knot after it). K = 1..N at every N would move the
first margin knot to t = dt -> 0, where theta -> 0 and the margins approach the one-parameter
family at the start (model.md 3.6 item 6), a different problem at every N.

Each case's result is kept in `--cache` (default runs/pairing-convergence.json) as soon as it is
done, so an interrupted study resumes where it stopped; `--write` renders the table from it.
The comparison is between the two pairings and against their own fine-dt limit (the Richardson
extrapolation of N = 120, 240 at the fitted order), nothing external.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OBJECTS = ("gear1", "gear2", "peg1", "peg2")
KINDS = ("mass", "com")
PAIRINGS = ("implicit", "explicit")
HORIZONS = (15, 30, 60, 120, 240)
#: margin field pairs per kind, and the factor to the printed unit (eps in N, r in mm)
FIELDS = {"mass": (("eps_plus", "eps_minus"), 1.0, "N"), "com": (("r_plus", "r_minus"), 1e3, "mm")}


def base_spec(obj: str, kind: str) -> Path:
    return ROOT / "specs" / f"{obj}-bilevel-{kind}.yaml"


def study_spec(path: Path, N: int, pairing: str):
    """The spec at `path` over its own total time N_paper dt_paper with N knots and `pairing`, K fixed in time."""
    from pivotspec.spec import load_spec, with_defaults

    paper = with_defaults(load_spec(path))
    T = paper.task.horizon * paper.task.dt
    first = max(1, math.ceil(N * paper.robustness.margin_knots.first / paper.task.horizon - 1e-9))
    text = (
        f"pivotspec: 1\nextends: {path.resolve()}\n"
        f"task: {{horizon: {N}, dt: {T / N!r}, finger_pairing: {pairing}}}\n"
        f"robustness: {{margin_knots: {{first: {first}}}}}\n"
    )
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as fh:
        fh.write(text)
    try:
        return load_spec(fh.name)
    finally:
        Path(fh.name).unlink()


def solve_case(obj: str, kind: str, N: int, pairing: str, time_limit: float | None = None) -> dict:
    """Solve and certify one case; margins in SI, times in s."""
    from pivotspec.api import solve_spec
    from pivotspec.check import certify_plan

    spec = study_spec(base_spec(obj, kind), N, pairing)
    start = time.perf_counter()
    solved = solve_spec(spec, time_limit=time_limit)
    wall = time.perf_counter() - start
    plan = solved.plan
    verdict = certify_plan(plan).verdict if plan.status == "optimal" else None
    worst = plan.margins.worst
    return {
        "object": obj, "kind": kind, "N": N, "pairing": pairing, "dt": spec.task.dt,
        "first_knot": spec.robustness.margin_knots.first,
        "status": plan.status, "verdict": verdict,
        "worst": {f: worst[f].value for f in FIELDS[kind][0]},
        "worst_knot": {f: worst[f].knot for f in FIELDS[kind][0]},
        "iterations": plan.solver["iterations"], "wall": wall,
    }


def key(obj, kind, N, pairing) -> str:
    return f"{obj}/{kind}/{N}/{pairing}"


def run_all(cache: Path, only: list[str] | None, time_limit: float) -> dict:
    """Every case not yet in the cache, coarse N first and the small pegs before the gears (the fine
    gear cases are the slow ones)."""
    done = json.loads(cache.read_text()) if cache.exists() else {}
    for N in HORIZONS:
        for obj in sorted(OBJECTS, key=lambda o: not o.startswith("peg")):
            for kind in KINDS:
                for pairing in PAIRINGS:
                    k = key(obj, kind, N, pairing)
                    if k in done or (only and not any(k.startswith(o) for o in only)):
                        continue
                    done[k] = solve_case(obj, kind, N, pairing, time_limit)
                    r = done[k]
                    print(f"{k}: {r['status']} {r['verdict']} {r['worst']} {r['wall']:.1f} s", flush=True)
                    tmp = cache.with_suffix(".tmp")
                    tmp.write_text(json.dumps(done, indent=1, sort_keys=True))
                    tmp.replace(cache)
    return done


def fit_order(dts, diffs) -> float | None:
    """Slope p of log|diff| = c + p log dt (least squares), over the cases with a nonzero difference."""
    pts = [(math.log(d), math.log(abs(x))) for d, x in zip(dts, diffs) if x is not None and abs(x) > 1e-9]
    if len(pts) < 3:
        return None
    x, y = np.array(pts).T
    return float(np.polyfit(x, y, 1)[0])


def limit(series: dict[int, float], order: float) -> float:
    """Richardson extrapolation of N = 120, 240 (dt halves) at the given order."""
    fine, mid = series[HORIZONS[-1]], series[HORIZONS[-2]]
    return fine + (fine - mid) / (2.0**order - 1.0)


def summarise(done: dict, obj: str, kind: str, paper_N: int) -> dict:
    """Per case: the two pairings' worst margins per N, their gap, its fitted order, the limit and each pairing's error at the paper's N."""
    fields, scale, unit = FIELDS[kind]
    out = {"rows": [], "fields": {}}
    for N in HORIZONS:
        pair = {p: done.get(key(obj, kind, N, p)) for p in PAIRINGS}
        out["rows"].append((N, pair))
    for f in fields:
        series = {p: {N: (r[p]["worst"][f] if r[p] and r[p]["verdict"] == "certified" else None) for N, r in out["rows"]} for p in PAIRINGS}
        dts = [r["implicit"]["dt"] for _, r in out["rows"] if r["implicit"]]
        gaps = [None if series["implicit"][N] is None or series["explicit"][N] is None else series["explicit"][N] - series["implicit"][N]
                for N in HORIZONS]
        order = fit_order(dts, gaps)
        complete = all(v is not None for s in series.values() for v in s.values())
        lim = None
        if complete:
            # both pairings extrapolated at order 1 (the scheme's order; the fitted order is reported beside it)
            lim = 0.5 * (limit(series["implicit"], 1.0) + limit(series["explicit"], 1.0))
        err = {p: (None if lim is None or series[p].get(paper_N) is None else series[p][paper_N] - lim) for p in PAIRINGS}
        out["fields"][f] = {"series": series, "gaps": gaps, "order": order, "limit": lim, "error_at_paper": err}
    return out


def render(done: dict) -> str:
    from pivotspec.spec import load_spec, with_defaults

    lines = [
        "# Which finger pairing to trust: convergence in dt",
        "",
        "Generated by `nice -n 10 .venv/bin/python benchmarks/pairing_convergence.py --write` (see its docstring).",
        "Each bilevel spec is solved over its paper's total time T (gears 6 s, pegs 1.5 s) with N knots,",
        "dt = T/N, omega_max = 3 (pi/2)/T at every N, and margins on the knots with t >= 0.1 s (the",
        "paper's first margin knot; the first knot after it when dt > 0.1 s). Worst-case margins",
        "(eps in N, r in mm) of certified plans; `-` marks a plan that is not certified (status in the",
        "last column). gap = explicit - implicit.",
        "",
    ]
    for obj in OBJECTS:
        for kind in KINDS:
            paper = with_defaults(load_spec(base_spec(obj, kind)))
            s = summarise(done, obj, kind, paper.task.horizon)
            fields, scale, unit = FIELDS[kind]
            lines += [f"## {obj} {kind} (paper: N = {paper.task.horizon}, dt = {paper.task.dt:g} s)", ""]
            head = ["N", "dt [s]"]
            for f in fields:
                head += [f"{f} implicit", f"{f} explicit", "gap"]
            head += ["verdicts (impl / expl)", "wall s (impl / expl)"]
            lines += ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
            for i, (N, pair) in enumerate(s["rows"]):
                if not all(pair.values()):
                    continue
                cells = [str(N), f"{pair['implicit']['dt']:.4g}"]
                for f in fields:
                    ser = s["fields"][f]["series"]
                    gap = s["fields"][f]["gaps"][i]
                    cells += [_fmt(ser[p][N], scale) for p in PAIRINGS] + [_fmt(gap, scale)]
                cells.append(" / ".join(_verdict(pair[p]) for p in PAIRINGS))
                cells.append(" / ".join(f"{pair[p]['wall']:.0f}" for p in PAIRINGS))
                lines.append("| " + " | ".join(cells) + " |")
            lines.append("")
            for f in fields:
                d = s["fields"][f]
                order = "n/a" if d["order"] is None else f"{d['order']:.2f}"
                lim = "n/a" if d["limit"] is None else _fmt(d["limit"], scale)
                errs = ", ".join(f"{p} {_fmt(e, scale)}" for p, e in d["error_at_paper"].items())
                lines.append(f"- {f}: gap ~ dt^p with p = {order}; fine-dt limit {lim} {unit}; error at the paper's dt: {errs} {unit}")
            lines.append("")
    return "\n".join(lines)


def _fmt(v, scale) -> str:
    return "-" if v is None else f"{v * scale:.4g}"


def _verdict(r) -> str:
    return r["verdict"] or r["status"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cache", type=Path, default=ROOT / "runs" / "pairing-convergence.json")
    ap.add_argument("--only", nargs="*", help="case prefixes to solve, e.g. peg2/mass")
    ap.add_argument("--write", action="store_true", help="write docs/pairing-convergence.md")
    ap.add_argument("--time-limit", type=float, default=600.0, help="wall-time limit of each case's solves [s]")
    ap.add_argument("--render-only", action="store_true", help="render the cache without solving")
    args = ap.parse_args(argv)
    args.cache.parent.mkdir(parents=True, exist_ok=True)
    done = json.loads(args.cache.read_text()) if args.render_only else run_all(args.cache, args.only, args.time_limit)
    text = render(done)
    print(text)
    if args.write:
        (ROOT / "docs" / "pairing-convergence.md").write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
