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
done, so an interrupted study resumes where it stopped; `--write` puts the tables between the
markers of docs/pairing-convergence.md. The comparison is between the two pairings and against
their own fine-dt limit (the two pairings' mean at the finest N solved), nothing external.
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
        "object": obj,
        "kind": kind,
        "N": N,
        "pairing": pairing,
        "dt": spec.task.dt,
        "first_knot": spec.robustness.margin_knots.first,
        "status": plan.status,
        "verdict": verdict,
        "worst": {f: worst[f].value for f in FIELDS[kind][0]},
        "worst_knot": {f: worst[f].knot for f in FIELDS[kind][0]},
        "iterations": plan.solver["iterations"],
        "wall": wall,
    }


def window_check() -> list[str]:
    """Which pairing is right at the gears' coarsest dt (0.4 s, N = 15, margins from t = 0.4 s):
    the same margin window at the paper's dt (N = 60, K from knot 4), both pairings."""
    from pivotspec.api import solve_spec
    from pivotspec.spec import load_spec

    lines = []
    for obj in ("gear1", "gear2"):
        for pairing in PAIRINGS:
            text = (
                f"pivotspec: 1\nextends: {base_spec(obj, 'mass').resolve()}\ntask: {{finger_pairing: "
                f"{pairing}}}\nrobustness: {{margin_knots: {{first: 4}}}}\n"
            )
            with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as fh:
                fh.write(text)
            try:
                plan = solve_spec(load_spec(fh.name)).plan
            finally:
                Path(fh.name).unlink()
            w = plan.margins.worst
            lines.append(
                f"| {obj} | mass | {pairing} | {plan.status} | {w['eps_plus'].value:.4g} | {w['eps_minus'].value:.4g} |"
            )
            print(lines[-1], flush=True)
    return lines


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


#: two margins closer than this (relative to the fine-dt limit) are the same margin. The solver's
#: own noise between plans of one local optimum is about 1e-8 relative in t+; t- enters the
#: objective t+ + alpha t- with alpha = 1e-3, so its noise is 1e3 times larger (1e-5 relative)
SAME = {0: 1e-6, 1: 1e-4}  # by position in the kind's (+, -) pair


def fit_order(dts: list[float], errors: list[float]) -> float | None:
    """Slope p of log|error| = c + p log dt (least squares) over the errors above SAME; None with fewer than 3."""
    pts = [(math.log(d), math.log(abs(e))) for d, e in zip(dts, errors) if e is not None and abs(e) > 0]
    if len(pts) < 3:
        return None
    x, y = np.array(pts).T
    return float(np.polyfit(x, y, 1)[0])


def summarise(done: dict, obj: str, kind: str, paper_N: int) -> dict:
    """Per margin field: both pairings' worst case per N (certified plans only), their gap, the
    fine-dt limit (the finest N's two values, averaged), each pairing's error against it, the
    first N from which that error stays below SAME, and the fitted order of the errors above it."""
    fields = FIELDS[kind][0]
    rows = [(N, {p: done.get(key(obj, kind, N, p)) for p in PAIRINGS}) for N in HORIZONS]
    out = {"rows": rows, "fields": {}}
    for i, f in enumerate(fields):
        series = {
            p: {N: (r[p]["worst"][f] if r[p] and r[p]["verdict"] == "certified" else None) for N, r in rows}
            for p in PAIRINGS
        }
        solved = [N for N in HORIZONS if all(series[p][N] is not None for p in PAIRINGS)]
        finest = solved[-1] if solved else None
        lim = None if finest is None else 0.5 * (series["implicit"][finest] + series["explicit"][finest])
        d = {"series": series, "finest": finest, "limit": lim, "gaps": {}, "errors": {}, "from_N": {}, "order": {}}
        for N in HORIZONS:
            d["gaps"][N] = None if N not in solved else series["explicit"][N] - series["implicit"][N]
        for p in PAIRINGS:
            # errors only where the margin window is the paper's (t >= 0.1 s): at coarser N it starts later
            errs = {
                N: series[p][N] - lim for N in HORIZONS if lim is not None and series[p][N] is not None and N >= paper_N
            }
            d["errors"][p] = errs
            big = [N for N, e in errs.items() if abs(e) > SAME[i] * max(abs(lim), 1e-12)]
            d["from_N"][p] = next((N for N in sorted(errs) if all(M < N for M in big)), None)
            dts = [done[key(obj, kind, N, p)]["dt"] for N in big]
            d["order"][p] = fit_order(dts, [errs[N] for N in big])
        out["fields"][f] = d
    return out


def render(done: dict) -> str:
    from pivotspec.spec import load_spec, with_defaults

    lines = [
        (
            "| object | uncertainty | margin | paper N | implicit at paper dt | explicit at paper dt | fine-dt limit "
            "(N) | implicit: same as the limit from N | explicit: same as the limit from N |"
        ),
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    details = []
    for obj in OBJECTS:
        for kind in KINDS:
            paper = with_defaults(load_spec(base_spec(obj, kind)))
            P = paper.task.horizon
            s = summarise(done, obj, kind, P)
            fields, scale, unit = FIELDS[kind]
            for f in fields:
                d = s["fields"][f]
                at = {p: _fmt(d["series"][p].get(P), scale) for p in PAIRINGS}
                lim = "-" if d["limit"] is None else f"{_fmt(d['limit'], scale)} ({d['finest']})"
                conv = {
                    p: "-" if d["from_N"][p] is None else str(d["from_N"][p]) + _order(d["order"][p]) for p in PAIRINGS
                }
                lines.append(
                    f"| {obj} | {kind} | {f} [{unit}] | {P} | {at['implicit']} | {at['explicit']} | {lim} | "
                    f"{conv['implicit']} | {conv['explicit']} |"
                )
            details += [f"### {obj} {kind} (paper: N = {P}, dt = {paper.task.dt:g} s)", ""]
            head = ["N", "dt [s]", "margins from t [s]"]
            for f in fields:
                head += [f"{f} implicit", f"{f} explicit", "gap"]
            head += ["verdict impl / expl", "IPOPT it impl / expl", "wall s impl / expl"]
            details += ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
            for N, pair in s["rows"]:
                if not any(pair.values()):
                    continue
                ref = next(r for r in pair.values() if r)
                cells = [str(N), f"{ref['dt']:.4g}", f"{ref['first_knot'] * ref['dt']:.3g}"]
                for f in fields:
                    d = s["fields"][f]
                    cells += [_fmt(d["series"][p][N], scale) for p in PAIRINGS] + [_fmt(d["gaps"][N], scale)]
                cells.append(" / ".join(_verdict(pair[p]) for p in PAIRINGS))
                cells.append(" / ".join("-" if not pair[p] else str(pair[p]["iterations"]) for p in PAIRINGS))
                cells.append(" / ".join("-" if not pair[p] else f"{pair[p]['wall']:.0f}" for p in PAIRINGS))
                details.append("| " + " | ".join(cells) + " |")
            details.append("")
    return "\n".join(lines + ["", "## Every case", ""] + details)


def _order(p: float | None) -> str:
    return "" if p is None else f" (error ~ dt^{p:.1f} before)"


def _fmt(v, scale) -> str:
    return "-" if v is None else f"{v * scale:.4g}"


def _verdict(r) -> str:
    return "not run" if not r else (r["verdict"] or r["status"])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cache", type=Path, default=ROOT / "runs" / "pairing-convergence.json")
    ap.add_argument("--only", nargs="*", help="case prefixes to solve, e.g. peg2/mass")
    ap.add_argument("--write", action="store_true", help="write docs/pairing-convergence.md")
    ap.add_argument("--time-limit", type=float, default=600.0, help="wall-time limit of each case's solves [s]")
    ap.add_argument("--render-only", action="store_true", help="render the cache without solving")
    ap.add_argument(
        "--window-check",
        action="store_true",
        help="only the 4 solves of `window_check` (gears, margins from 0.4 s, N = 60)",
    )
    args = ap.parse_args(argv)
    args.cache.parent.mkdir(parents=True, exist_ok=True)
    if args.window_check:
        window_check()
        return 0
    done = json.loads(args.cache.read_text()) if args.render_only else run_all(args.cache, args.only, args.time_limit)
    text = render(done)
    print(text)
    if args.write:
        doc = ROOT / "docs" / "pairing-convergence.md"
        begin, end = "<!-- pairing_convergence -->", "<!-- /pairing_convergence -->"
        head, rest = doc.read_text().split(begin)
        doc.write_text(f"{head}{begin}\n{text}\n{end}{rest.split(end)[1]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
