"""Reference plans of the 12 shipped specs (tests/compile/test_reference.py): status, the objective
the starts are ranked by, the margins and, since the plans are canonical (docs/selection.md), every
knot's angle, finger position and forces.

    .venv/bin/python benchmarks/make_reference_margins.py [OUT.json]
"""

import json
import multiprocessing
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
KNOTS = ("theta", "p_y", "f_nP", "f_tP", "f_nA", "f_nB")


def one(path):
    from pivotspec.api import solve_spec
    from pivotspec.pipeline.multistart import score
    from pivotspec.spec import load_spec

    plan = solve_spec(load_spec(path)).plan
    knots = {name: getattr(plan.knots, name) for name in KNOTS}
    return Path(path).stem, {
        "status": plan.status,
        "margins": plan.margins.model_dump(mode="json"),
        "score": score(plan),
        "knots": knots,
    }


if __name__ == "__main__":
    paths = sorted(str(p) for p in (ROOT / "specs").glob("*.yaml"))
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        out = dict(pool.map(one, paths))
    Path(sys.argv[1] if len(sys.argv) > 1 else ROOT / "tests" / "data" / "reference-margins.json").write_text(
        json.dumps(out, indent=1, sort_keys=True)
    )
