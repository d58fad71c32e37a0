"""Benchmark of the MPEC engine: backends (NL import vs SX translator) and strategies
(warm-started relaxation homotopy vs one direct solve) on the test problems, plus a scalable
contact-implicit MPEC.

    .venv/bin/python benchmarks/mpec_bench.py            # print the tables
    .venv/bin/python benchmarks/mpec_bench.py --write    # also write docs/mpec-benchmark.md
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import casadi
import pyomo

sys.path.insert(0, str(Path(__file__).resolve().parent))

from mpec_problems import BILEVELS, MPECS, contact_mpec

from pivotspec.solve import solve_mpec

RUNS = [("nl", "default"), ("nl", "direct"), ("translator", "default"), ("translator", "direct")]
KNOTS = [15, 30, 60, 120, 240]
#: The translator's NLP has no presolve; past this size its runs take minutes and are skipped.
TRANSLATOR_MAX_KNOTS = 60


def _cell(result, reference=None) -> str:
    """'status it / compile+solve s' and a mark when the objective misses the reference."""
    miss = ""
    if (
        reference is not None
        and result.status == "optimal"
        and abs(result.objective - reference) > 1e-6 * max(1.0, abs(reference))
    ):
        miss = f" (f={result.objective:.4g})"
    status = "ok" if result.status == "optimal" else result.status
    return f"{status}{miss} {result.iterations} it {result.compile_time:.3f}+{result.solve_time:.3f}s"


def problem_table() -> list[str]:
    head = (
        "| problem | f* (literature) | "
        + " | ".join(f"{b} {'homotopy' if p == 'default' else 'direct'}" for b, p in RUNS)
        + " |"
    )
    lines = [head, "|" + " --- |" * (2 + len(RUNS))]
    for problem in MPECS + BILEVELS:
        cells = []
        for backend, profile in RUNS:
            result = solve_mpec(problem.build().model, profile, backend=backend)
            cells.append(_cell(result, problem.objective))
        lines.append(f"| {problem.name} | {problem.objective:.6g} | " + " | ".join(cells) + " |")
    return lines


def contact_table() -> list[str]:
    lines = [
        "| knots | pairs | nl homotopy | nl direct | translator homotopy |",
        "| --- | --- | --- | --- | --- |",
    ]
    for n in KNOTS:
        cells = []
        for backend, profile in (("nl", "default"), ("nl", "direct"), ("translator", "default")):
            if backend == "translator" and n > TRANSLATOR_MAX_KNOTS:
                cells.append("skipped")
                continue
            start = time.perf_counter()
            model = contact_mpec(n)
            build = time.perf_counter() - start
            result = solve_mpec(model, profile, backend=backend, time_limit=300)
            cells.append(f"{_cell(result)} f={result.objective:.4f} (build {build:.2f}s)")
        lines.append(f"| {n} | {8 * n} | " + " | ".join(cells) + " |")
    return lines


def report() -> str:
    header = [
        "# MPEC engine benchmark",
        "",
        (
            f"Machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
            f"Pyomo {pyomo.version.version}, CasADi {casadi.__version__} (bundled IPOPT, MUMPS)."
        ),
        "",
        "Each cell: status (`ok` = certified optimal), total IPOPT iterations, compile + solve time.",
        "`homotopy` = profile `default` (eps 1e-1 -> 1e-10 by x0.1, then a polish stage at 0,",
        "warm-started primal and multipliers); `direct` = profile `direct` (one solve, products <= 0).",
        "`(f=...)` marks a certified point whose objective is *not* the literature optimum (another",
        "local solution). Compared against: the literature optimum of each problem, and between",
        "columns the NL-import and SX-translator backends and homotopy vs direct on the same model.",
        "",
        "## Test problems (MacMPEC and bilevel LPs)",
        "",
    ]
    contact = [
        "",
        "## Scalable contact MPEC (`contact_mpec(n)`: two boxes, Coulomb friction, wall; 8 pairs/knot)",
        "",
        "Horizon 3 s, dt = 3/n. Reference (architecture.md, same machine kind): 60 knots / 480 pairs",
        "compiled in ~0.2 s and solved by the homotopy in ~1.6 s (~400 iterations).",
        "",
    ]
    return "\n".join(header + problem_table() + contact + contact_table()) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="write docs/mpec-benchmark.md")
    args = parser.parse_args()
    text = report()
    print(text)
    if args.write:
        out = Path(__file__).resolve().parents[1] / "docs" / "mpec-benchmark.md"
        out.write_text(text, encoding="utf-8")
        print(f"written to {out}")


if __name__ == "__main__":
    main()
