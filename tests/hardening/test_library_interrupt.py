"""Issue 9 item 1, as a library (no `pivotspec` script, Python's own SIGINT handling): Ctrl-C in
IPOPT raises KeyboardInterrupt instead of being swallowed by CasADi and carried on into a plan."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

from hardening_support import ROOT

# the main spec at N = 240, whose bilevel stages are long enough (0.3-1 s each) to signal into
SPEC = f"pivotspec: 1\nextends: {(ROOT / 'specs/gear1-bilevel-mass.yaml').as_posix()}\ntask: {{horizon: 240}}\n"
SCRIPT = """
import logging, sys
logging.basicConfig(level=logging.INFO, format="%(message)s")
from pivotspec.api import solve_spec
from pivotspec.spec import load_spec
try:
    solved = solve_spec(load_spec(sys.argv[1]))
except KeyboardInterrupt:
    print("KeyboardInterrupt", file=sys.stderr, flush=True)
    sys.exit(42)
print("plan", solved.plan.status, file=sys.stderr, flush=True)
"""


def _default_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_in_ipopt_raises_keyboard_interrupt(tmp_path):
    spec = tmp_path / "long.yaml"
    spec.write_text(SPEC)
    # started as a terminal starts it, with SIGINT at its default: a suite run as a background job
    # (a CI runner, `make test &`) ignores SIGINT, the child would inherit that and rightly ignore Ctrl-C
    cmd = [sys.executable, "-c", SCRIPT, str(spec)]
    proc = subprocess.Popen(
        cmd,
        cwd=ROOT,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_default_sigint,  # noqa: PLW1509 - only signal.signal runs before exec
    )
    seen, lines = 0, []
    while seen < 1 and (line := proc.stderr.readline()):
        lines.append(line)
        # the bilevel solve's first stage (the benchmark solve has 11 stages, the bilevel 10 without
        # a polish): 0.8 s in IPOPT, so the signal lands inside IPOPT however loaded the machine is
        seen += "IPOPT stage 1/10: eps=0.1" in line
    time.sleep(0.05)  # into the stage's IPOPT call (the marker is logged just before it)
    proc.send_signal(signal.SIGINT)
    lines.append(proc.stderr.read())
    proc.wait(timeout=120)
    output = "".join(lines)
    assert proc.returncode == 42, output
    assert "IPOPT stopped by the signal" in output and "plan " not in output
