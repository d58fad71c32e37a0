"""A mass sweep in Python: plan a shipped spec for several part masses, each solved and certified as
`pivotspec compile-solve` does, and plot the worst-case mass margins against the mass
(docs/python-api.md, "A mass sweep").

    .venv/bin/python examples/mass_sweep.py --out /tmp/pivotspec-sweep [--masses 0.035,0.0375,0.04]

Each mass is `ps.solve`d (a fresh compile and solve, the CLI's plan): for a few masses that costs
little more than re-solving one compiled `Planner`, which pays off over many small steps, where
`ps.batch` of a sweep file uses one with a fresh solve as its fallback (docs/batch.md). Writes
mass-sweep.png, mass-sweep.csv and one run directory per mass into --out (default: a new temporary
folder), nothing into the repository.
"""

from __future__ import annotations

import argparse
import csv
import tempfile
from pathlib import Path
from typing import NamedTuple

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt

import pivotspec as ps

SPEC = Path(__file__).resolve().parents[1] / "specs" / "peg1-bilevel-mass.yaml"


class Row(NamedTuple):
    """One mass of the sweep: the mass [kg], the worst-case margins eps+* and eps-* [N] (None: no plan
    at that mass) and whether the plan is certified."""

    mass: float
    eps_plus: float | None
    eps_minus: float | None
    certified: bool


def sweep(spec: ps.Spec, masses: list[float], out: Path) -> list[Row]:
    """Solve and check `spec` at each mass; a mass without a plan is a row without margins."""
    rows: list[Row] = []
    for mass in masses:
        spec.object.mass = mass
        try:
            run = ps.solve(spec, out=out)
        except ps.SolveFailed as exc:
            print(f"mass {1e3 * mass:g} g: no plan ({exc.status})")
            rows.append(Row(mass, None, None, False))
            continue
        eps_plus, eps_minus = run.margins["eps_plus"], run.margins["eps_minus"]
        rows.append(Row(mass, eps_plus, eps_minus, run.certified))
        print(
            f"mass {1e3 * mass:g} g: eps+* {eps_plus!r} N, eps-* {eps_minus!r} N, certified {run.certified}, {run.path}"
        )
    return rows


def plot(rows: list[Row], path: Path) -> None:
    """eps+* and eps-* [N] against the mass [g], one marker per mass with a plan."""
    fig, ax = plt.subplots(figsize=(3.5, 2.6), layout="constrained")
    for label, marker, margins in (
        ("eps+*", "o", [r.eps_plus for r in rows]),
        ("eps-*", "s", [r.eps_minus for r in rows]),
    ):
        points = [(1e3 * r.mass, eps) for r, eps in zip(rows, margins) if eps is not None]
        ax.plot([g for g, _ in points], [eps for _, eps in points], marker=marker, label=label)
    ax.set_xlabel("mass [g]")
    ax.set_ylabel("worst-case margin [N]")
    ax.legend()
    fig.savefig(path, dpi=150)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--out", type=Path, default=None, help="folder for the figure, the table and the runs (default: a temp dir)"
    )
    parser.add_argument("--spec", type=Path, default=SPEC, help="a mass-robust spec file")
    parser.add_argument("--masses", default="0.035,0.0375,0.04", help="comma-separated masses [kg]")
    args = parser.parse_args()
    out = args.out or Path(tempfile.mkdtemp(prefix="pivotspec-"))
    out.mkdir(parents=True, exist_ok=True)

    rows = sweep(ps.load_spec(args.spec), [float(m) for m in args.masses.split(",")], out)
    with open(out / "mass-sweep.csv", "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["mass [kg]", "eps_plus [N]", "eps_minus [N]", "certified"])
        writer.writerows(rows)
    plot(rows, out / "mass-sweep.png")
    print(f"wrote {out / 'mass-sweep.png'} and {out / 'mass-sweep.csv'}")


if __name__ == "__main__":
    main()
