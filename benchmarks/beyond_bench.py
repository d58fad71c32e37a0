"""Margins beyond the paper (docs/beyond.md): lexicographic objective, the gear-1 CoM front, joint boxes.

    .venv/bin/python benchmarks/beyond_bench.py            # solve, certify, print the tables
    .venv/bin/python benchmarks/beyond_bench.py --write    # also write docs/beyond-results.md and its figure

Every plan is solved by `pivotspec.api.solve_spec` (benchmark, then bilevel, then for
`lexicographic` the second solve) and certified by `pivotspec.check.certify_plan`; a plan that is
not certified is printed as such and fails the run. Three parts:

1. all 8 shipped bilevel specs, weighted (the paper's alpha) against lexicographic with F = 1 and
   F = 0.5: asserts primary(F) >= F x primary(weighted) and, for F = 1, secondary >= secondary(weighted)
   (issue 13), to the margins' own tolerance;
2. the gear-1 CoM front: F = 1.0, 0.9, 0.6, 0.5, 0.3 (r+* against r-*), against the paper's plan;
3. the joint boxes [mass, com] and [mass, friction] of the four objects: the box's half-widths and
   the one-dimensional margins of the same plan.
"""

from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OBJECTS = ("gear1", "gear2", "peg1", "peg2")
KINDS = ("mass", "com")
FRACTION = 0.5  # the documented F of specs/beyond/gear1-com-lexicographic.yaml
FRONT = (1.0, 0.9, 0.6, 0.5, 0.3)
PAPER_COM = (3.43, 2.70)  # the paper's gear-1 CoM plan, r+* and r-* [mm] (issue 13)
MARGIN = {"mass": ("eps_plus", "eps_minus", 1.0, "N"), "com": ("r_plus", "r_minus", 1e3, "mm")}
TOL = {"mass": 1e-6, "com": 1e-9}  # the kinds' margin tolerances (SI), as the certificate's


def _variant(obj: str, kind: str, **robustness):
    from pivotspec.spec import load_spec

    spec = load_spec(ROOT / f"specs/{obj}-bilevel-{kind}.yaml")
    name = "-".join([spec.name, *(f"{k}={v}" for k, v in robustness.items())]).replace("+", "_")
    return spec.model_copy(update={"name": name, "robustness": spec.robustness.model_copy(update=robustness)})


def solve(case: tuple[str, str, dict]) -> dict:
    """Solve and certify one variant; its worst margins (SI) by field, status, verdict, wall time."""
    from pivotspec.api import solve_spec
    from pivotspec.check import certify_plan

    obj, kind, robustness = case
    start = time.perf_counter()
    solved = solve_spec(_variant(obj, kind, **robustness))
    cert = certify_plan(solved.plan) if solved.plan.status == "optimal" else None
    return {
        "object": obj, "kind": kind, **robustness,
        "status": solved.plan.status, "verdict": None if cert is None else cert.verdict,
        "worst": {f: w.value for f, w in solved.plan.margins.worst.items()},
        "wall": time.perf_counter() - start,
    }  # fmt: skip


def _cases() -> list[tuple[str, str, dict]]:
    cases = [(o, k, {}) for o in OBJECTS for k in KINDS]
    cases += [
        (o, k, {"objective": "lexicographic", "primary_fraction": f})
        for o in OBJECTS
        for k in KINDS
        for f in (1.0, FRACTION)
    ]
    cases += [
        ("gear1", "com", {"objective": "lexicographic", "primary_fraction": f})
        for f in FRONT
        if f not in (1.0, FRACTION)
    ]
    cases += [(o, "mass", {"uncertainty": u}) for o in OBJECTS for u in ("mass+com", "mass+friction")]
    return cases


def _find(rows, obj, kind, **robustness) -> dict:
    return next(
        r
        for r in rows
        if r["object"] == obj
        and r["kind"] == kind
        and all(r.get(k) == v for k, v in robustness.items())
        and set(robustness) == set(r) - {"object", "kind", "status", "verdict", "worst", "wall"}
    )


def _fmt(v: float | None, factor: float) -> str:
    return "n/a" if v is None else f"{v * factor:.4g}"


def lexicographic_table(rows) -> tuple[list[str], list[str]]:
    """Part 1 as markdown lines, and the failed assertions."""
    out = [
        (
            "| spec | weighted + / - | lexicographic F = 1: + / - | lexicographic F = 0.5: + / - | unit | F = 1: + "
            ">= w, - >= w | F = 0.5: + >= 0.5 w |"
        ),
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    failures = []
    for obj in OBJECTS:
        for kind in KINDS:
            plus, minus, factor, unit = MARGIN[kind]
            w = _find(rows, obj, kind)["worst"]
            one = _find(rows, obj, kind, objective="lexicographic", primary_fraction=1.0)["worst"]
            half = _find(rows, obj, kind, objective="lexicographic", primary_fraction=FRACTION)["worst"]
            ok1 = one[plus] >= w[plus] - TOL[kind] and one[minus] >= w[minus] - TOL[kind]
            ok2 = half[plus] >= FRACTION * w[plus] - TOL[kind]
            name = f"{obj}-bilevel-{kind}"
            failures += [f"{name}: F = 1 gives up a margin"] * (not ok1) + [
                f"{name}: F = {FRACTION} primary below F x weighted"
            ] * (not ok2)
            cells = [f"{_fmt(d[plus], factor)} / {_fmt(d[minus], factor)}" for d in (w, one, half)]
            out.append(
                f"| {name} | {' | '.join(cells)} | {unit} | {'yes' if ok1 else 'NO'} | {'yes' if ok2 else 'NO'} |"
            )
    return out, failures


def front_table(rows) -> tuple[list[str], list[tuple[float, float, float]]]:
    out = ["| F | r+* [mm] | r-* [mm] | beats the paper's 3.43 / 2.70 mm on both |", "| --- | --- | --- | --- |"]
    points = []
    for f in FRONT:
        w = _find(rows, "gear1", "com", objective="lexicographic", primary_fraction=f)["worst"]
        rp, rm = 1e3 * w["r_plus"], 1e3 * w["r_minus"]
        points.append((f, rp, rm))
        out.append(f"| {f:g} | {rp:.4g} | {rm:.4g} | {'yes' if rp >= PAPER_COM[0] and rm >= PAPER_COM[1] else 'no'} |")
    return out, points


def joint_table(rows) -> list[str]:
    out = [
        (
            "| object | box | eps half-width [N] | z half-width | 1-D margins of the same plan: eps+* / eps-* [N], "
            "r+* / r-* [mm], delta+* / delta-* |"
        ),
        "| --- | --- | --- | --- | --- |",
    ]
    for obj in OBJECTS:
        for u, (e, z, zf, zu) in (
            ("mass+com", ("box_mc_eps", "box_mc_r", 1e3, "mm")),
            ("mass+friction", ("box_mf_eps", "box_mf_delta", 1.0, "-")),
        ):
            w = _find(rows, obj, "mass", uncertainty=u)["worst"]
            one = (
                f"{_fmt(w['eps_plus'], 1)} / {_fmt(w['eps_minus'], 1)}, {_fmt(w['r_plus'], 1e3)} / "
                f"{_fmt(w['r_minus'], 1e3)}, "
                f"{_fmt(w['delta_plus'], 1)} / {_fmt(w['delta_minus'], 1)}"
            )
            out.append(f"| {obj} | [{u.replace('+', ', ')}] | {_fmt(w[e], 1)} | {_fmt(w[z], zf)} {zu} | {one} |")
    return out


def front_figure(points, path: Path) -> None:
    """r-* against r+* along the front, with the weighted and the paper's plans, in the report's style."""
    from pivotspec.report.style import figure, paper_style, save

    with paper_style():
        fig, ax = figure(3.4, 2.6)
        ax.plot(
            [p[1] for p in points],
            [p[2] for p in points],
            color="black",
            marker="o",
            label="lexicographic, F as marked",
        )
        for f, rp, rm in points:
            ax.annotate(f"F = {f:g}", (rp, rm), textcoords="offset points", xytext=(4, 4), fontsize=6)
        ax.plot(*PAPER_COM, color="#d55e00", marker="s", linestyle="none", label="the paper's plan")
        ax.set_xlabel("r+* (CoM away from the wall) [mm]")
        ax.set_ylabel("r-* (toward the wall) [mm]")
        ax.set_title("gear 1, CoM: trade-off front", loc="left")
        ax.legend(loc="best")
        save(fig, path, "png")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--write", action="store_true", help="write docs/beyond-results.md and docs/figures/gear1-com-front.png"
    )
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    start = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(solve, _cases()))
    bad = [f"{r['object']}-{r['kind']} {r}" for r in rows if r["verdict"] != "certified"]
    lex, failures = lexicographic_table(rows)
    front, points = front_table(rows)
    joint = joint_table(rows)
    total = time.perf_counter() - start
    text = "\n".join(
        [
            "# Margins beyond the paper: measured (generated)",
            "",
            (
                f"Written by `.venv/bin/python benchmarks/beyond_bench.py --write` ({len(rows)} plans, every one "
                "solved and certified; "
                f"{total:.0f} s wall with {args.workers} workers). What the numbers mean: docs/beyond.md and "
                "docs/joint-uncertainty.md."
            ),
            "",
            "## Lexicographic against weighted, all 8 bilevel specs",
            "",
            "Worst-case margins '+' / '-' (the primary is '+': eps+* lighter, r+* CoM away from the wall).",
            "",
            *lex,
            "",
            "## The gear-1 CoM front",
            "",
            "![gear-1 CoM front](figures/gear1-com-front.png)",
            "",
            *front,
            "",
            "## Joint boxes of the four objects",
            "",
            (
                "Box eps in [-k s, k s] x z in [-s, s] with the default proportions k (|mg| / c_x for [mass, "
                "com], |mg| / mu_A for "
                "[mass, friction]); half-widths k s* and s* at the worst knot."
            ),
            "",
            *joint,
            "",
        ]
    )
    print(text)
    if args.write:
        from pivotspec.outputfiles import write_text_atomic

        write_text_atomic(ROOT / "docs/beyond-results.md", text)
        front_figure(points, ROOT / "docs/figures/gear1-com-front.png")
    for line in bad + failures:
        print("FAILED:", line, file=sys.stderr)
    return 1 if bad or failures else 0


if __name__ == "__main__":
    sys.exit(main())
