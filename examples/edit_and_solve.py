"""Edit a spec in Python and solve it: load a shipped spec, change the part's mass, plan, print the
worst-case margins and the certificate's verdict (docs/python-api.md).

    .venv/bin/python examples/edit_and_solve.py --out /tmp/pivotspec-example [--mass 0.04]

Writes the run directory under --out (default: a new temporary folder), nothing into the repository.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import pivotspec as ps

SPEC = Path(__file__).resolve().parents[1] / "specs" / "peg1-bilevel-mass.yaml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--out", type=Path, default=None, help="parent folder of the run directory (default: a temp dir)"
    )
    parser.add_argument("--spec", type=Path, default=SPEC, help="the spec file to start from")
    parser.add_argument("--mass", type=float, default=0.04, help="the part's mass to plan for [kg]")
    args = parser.parse_args()
    out = args.out or Path(tempfile.mkdtemp(prefix="pivotspec-"))

    spec = ps.load_spec(args.spec)  # a SpecError says file:line:col of every problem
    spec.object.mass = args.mass  # validated on assignment; the bounds that follow from it are re-derived
    run = ps.solve(spec, out=out)  # raises ps.SolveFailed when IPOPT finds no plan
    for field, value in run.margins.items():  # SI: eps [N], r [m], delta and finger margin [-]
        print(f"{field} = {value!r}")
    print(f"certified: {run.certified} ({len(run.certificate.checks) if run.certificate else 0} checks)")
    print(f"run directory: {run.path}")


if __name__ == "__main__":
    main()
