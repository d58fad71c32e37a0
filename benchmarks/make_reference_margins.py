"""Reference margins of the 12 shipped specs, made before the pivotspec/model refactor (issue 8)."""
import json, sys, multiprocessing
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
ROOT = Path(__file__).resolve().parents[1]

def one(path):
    from pivotspec.api import solve_spec
    from pivotspec.spec import load_spec
    from pivotspec.solve.multistart import score
    plan = solve_spec(load_spec(path)).plan
    return Path(path).stem, {"status": plan.status, "margins": plan.margins.model_dump(mode="json"), "score": score(plan)}

if __name__ == "__main__":
    paths = sorted(str(p) for p in (ROOT / "specs").glob("*.yaml"))
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        out = dict(pool.map(one, paths))
    Path(sys.argv[1] if len(sys.argv) > 1 else ROOT / "tests" / "data" / "reference-margins.json").write_text(json.dumps(out, indent=1, sort_keys=True))
