"""The solver process of a batch worker: `python -m pivotspec.batch.solver PARENT_PID`.

A worker hands specs to this process one at a time (a JSON line on stdin, a JSON row back), so
the imports (Pyomo, CasADi, CVXPY; ~2.5 s) are paid once per worker, the NLP of a sweep's variants
once per structure (`pivotspec.batch.resolve`: its Planners live here), and a spec whose IPOPT does
not return can be stopped by killing this process without losing the worker. It dies with its
worker (Linux: parent-death signal), so a killed worker or driver leaves no solver running on.
"""

from __future__ import annotations

import ctypes
import json
import os
import signal
import sys
import time
import traceback
from pathlib import Path

PR_SET_PDEATHSIG = 1


def _die_with_parent(parent: int) -> None:
    """Ask the kernel for SIGKILL when the worker that started this process exits (Linux only)."""
    if sys.platform.startswith("linux"):
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    if os.getppid() != parent:  # the worker died before the request above took effect
        os._exit(1)


def handle(request: dict) -> dict:
    """Run one variant and return its row's result columns, read back from its run directory."""
    from pivotspec.rundir import run_path
    from pivotspec.spec import Spec

    from .resolve import run_variant
    from .runs import read_run, run_result

    spec = Spec.model_validate(request["spec"])
    path = run_path(spec, request["profile"], Path(request["out"]))
    if path.name != request["key"]:
        return {
            "status": "error",
            "verdict": None,
            "reason": f"run key {path.name} differs from the driver's {request['key']}",
        }
    start = time.perf_counter()
    try:
        run_variant(spec, request["profile"], Path(request["out"]), request["time_limit"], sweep=request["sweep"])
        result = run_result(read_run(path, spec))
    except Exception as exc:  # noqa: BLE001 - one spec's failure is its row, the batch goes on
        traceback.print_exc()
        where = traceback.extract_tb(exc.__traceback__)[-1]
        reason = f"{type(exc).__name__}: {exc} (at {Path(where.filename).name}:{where.lineno})"
        return {"status": "error", "verdict": None, "reason": reason, "worker_time [s]": time.perf_counter() - start}
    return {**result, "worker_time [s]": time.perf_counter() - start, "reused": False}


def main(argv: list[str]) -> None:
    """Serve requests until stdin closes; replies go to the original stdout, anything printed to stderr."""
    _die_with_parent(int(argv[1]))
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C reaches the whole process group: the driver handles it
    replies = os.fdopen(os.dup(1), "w", buffering=1)
    os.dup2(2, 1)  # a library printing to stdout must not corrupt the replies
    # the warm imports every later spec reuses: Pyomo, CasADi, the compiler
    import pivotspec.pipeline.solving  # noqa: F401

    replies.write(json.dumps({"ready": os.getpid()}) + "\n")
    for line in sys.stdin:
        replies.write(json.dumps(handle(json.loads(line))) + "\n")


if __name__ == "__main__":
    main(sys.argv)
