"""Does multi-start find better plans? (issue 13 item 5)

    nice -n 10 .venv/bin/python benchmarks/multistart_bench.py            # solve (resumable), print
    nice -n 10 .venv/bin/python benchmarks/multistart_bench.py --write    # also write docs/multistart.md

Solves the 8 shipped bilevel specs and the bilevel variants of the gear-1 mass sweep
(specs/sweeps/gear1-mass-mismatch.yaml at 100, 110, 170 g; 140 g is the shipped spec) with the
`multistart` profile (pivotspec/solvers/multistart.yaml: the benchmark start and 7 quasi-static
sweeps), one start after the other in this process (PIVOTSPEC_START_WORKERS=1), and compares
every start's outcome against the first start, `benchmark`, which is what a single-start profile
(`pivoting`, the default) returns. Results are kept per spec (in
runs/multistart-bench-<pairing>.json, `--pairing` sets every spec's `task.finger_pairing`) as
each spec finishes; `--write` renders every pairing measured so far.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAIRINGS = ("explicit", "implicit")
FIELDS = {"mass": ("eps_plus", "eps_minus", 1.0, "N"), "com": ("r_plus", "r_minus", 1e3, "mm")}


def specs(pairing: str):
    """The measured specs with `task.finger_pairing` set to `pairing`."""
    from pivotspec.spec import load_spec, load_specs

    shipped = [load_spec(p) for p in sorted((ROOT / "specs").glob("*-bilevel-*.yaml"))]
    sweep = [
        s
        for s in load_specs(ROOT / "specs/sweeps/gear1-mass-mismatch.yaml")
        if s.robustness.uncertainty == "mass" and abs(s.object.mass - 0.14) > 1e-9
    ]
    return [
        s.model_copy(update={"task": s.task.model_copy(update={"finger_pairing": pairing})}) for s in shipped + sweep
    ]


def one(spec) -> dict:
    from pivotspec.api import solve_spec

    begin = time.perf_counter()
    plan = solve_spec(spec, "multistart").plan
    return {
        "uncertainty": spec.robustness.uncertainty,
        "pairing": spec.task.finger_pairing,
        "status": plan.status,
        "wall": time.perf_counter() - begin,
        "starts": [s.model_dump(mode="json") for s in plan.starts],
    }


def render(done: dict) -> str:
    lines = [
        (
            "| spec | first start (benchmark): + / - | best start | best: + / - | gain in + | certified starts | "
            "starts better than the first (> 1e-6 rel.) | wall s (8 starts, 1 process) |"
        ),
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name, r in done.items():
        plus, minus, scale, unit = FIELDS[r["uncertainty"]]
        first, kept = r["starts"][0], next(s for s in r["starts"] if s["kept"])
        certified = [s for s in r["starts"] if s["score"] is not None]
        better = [
            s["start"] for s in certified if first["score"] is not None and s["score"] > first["score"] * (1 + 1e-6)
        ]

        def pm(s, plus=plus, minus=minus, scale=scale, unit=unit):  # this row's fields, bound now
            return (
                f"{s['margins'][plus] * scale:.4g} / {s['margins'][minus] * scale:.4g} {unit}"
                if s["score"] is not None
                else s["status"]
            )

        gain = (
            "-"
            if first["score"] is None or kept["score"] is None
            else f"{(kept['margins'][plus] - first['margins'][plus]) * scale:+.3g} {unit}"
        )
        lines.append(
            f"| {name} | {pm(first)} | {kept['start']} | {pm(kept)} | {gain} | {len(certified)}/{len(r['starts'])} | "
            f"{', '.join(better) or 'none'} | {r['wall']:.0f} |"
        )
    lines += [
        "",
        "Per start (score = t+ + alpha t- from the closed-form margins, SI; `-`: not certified):",
        "",
        "| spec | " + " | ".join(s["start"] for s in next(iter(done.values()))["starts"]) + " |",
        "|" + " --- |" * (1 + len(next(iter(done.values()))["starts"])),
    ]
    for name, r in done.items():
        cells = [("-" if s["score"] is None else f"{s['score']:.6g}") + ("*" if s["kept"] else "") for s in r["starts"]]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--pairing",
        choices=PAIRINGS,
        default="implicit",
        help="task.finger_pairing of every spec (default: implicit, the spec default)",
    )
    ap.add_argument("--write", action="store_true", help="replace the measured table in docs/multistart.md")
    ap.add_argument("--only", nargs="*", help="spec names to solve (default: all)")
    args = ap.parse_args(argv)
    os.environ["PIVOTSPEC_START_WORKERS"] = "1"  # the machine is shared: one process
    cache = ROOT / "runs" / f"multistart-bench-{args.pairing}.json"
    cache.parent.mkdir(parents=True, exist_ok=True)
    done = json.loads(cache.read_text()) if cache.exists() else {}
    for spec in specs(args.pairing):
        if spec.name in done or (args.only and spec.name not in args.only):
            continue
        done[spec.name] = one(spec)
        print(f"{spec.name}: {done[spec.name]['status']} {done[spec.name]['wall']:.0f} s", flush=True)
        tmp = cache.with_suffix(".tmp")
        tmp.write_text(json.dumps(done, indent=1))
        tmp.replace(cache)
    tables = []
    for pairing in PAIRINGS:  # every pairing measured so far
        path = ROOT / "runs" / f"multistart-bench-{pairing}.json"
        if path.exists():
            tables.append(f"### finger pairing {pairing}\n\n{render(json.loads(path.read_text()))}\n")
    table = "\n".join(tables)
    print(table)
    if args.write:
        doc = ROOT / "docs" / "multistart.md"
        text = doc.read_text()
        begin, end = "<!-- multistart_bench -->", "<!-- /multistart_bench -->"
        head, rest = text.split(begin)
        doc.write_text(f"{head}{begin}\n{table}\n{end}{rest.split(end)[1]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
