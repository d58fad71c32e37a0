"""Issue 9 item 1, as a library (no `pivotspec` script, Python's own SIGINT handling): Ctrl-C in
IPOPT raises KeyboardInterrupt instead of being swallowed by CasADi and carried on into a plan."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

from hardening_support import ROOT

SCRIPT = f"""
import logging, sys
logging.basicConfig(level=logging.INFO, format="%(message)s")
from pivotspec.api import solve_spec
from pivotspec.spec import load_spec
try:
    solved = solve_spec(load_spec({str(ROOT / "specs/gear1-bilevel-mass.yaml")!r}))
except KeyboardInterrupt:
    print("KeyboardInterrupt", file=sys.stderr, flush=True)
    sys.exit(42)
print("plan", solved.plan.status, file=sys.stderr, flush=True)
"""


def _default_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_in_ipopt_raises_keyboard_interrupt():
    # started as a terminal starts it, with SIGINT at its default: a suite run as a background job
    # (a CI runner, `make test &`) ignores SIGINT, the child would inherit that and rightly ignore Ctrl-C
    proc = subprocess.Popen([sys.executable, "-c", SCRIPT], cwd=ROOT, stderr=subprocess.PIPE, text=True, preexec_fn=_default_sigint)
    seen, lines = 0, []
    while seen < 2 and (line := proc.stderr.readline()):
        lines.append(line)
        # the second one: the bilevel solve's last stage (eps = 0), its longest IPOPT call (about 1 s),
        # so the signal lands inside IPOPT however loaded the machine is
        seen += "IPOPT stage 11/11: eps=0" in line
    time.sleep(0.05)  # into the stage's IPOPT call (the marker is logged just before it)
    proc.send_signal(signal.SIGINT)
    lines.append(proc.stderr.read())
    proc.wait(timeout=120)
    output = "".join(lines)
    assert proc.returncode == 42, output
    assert "IPOPT stopped by the signal" in output and "plan " not in output
