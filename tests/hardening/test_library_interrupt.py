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


def test_ctrl_c_in_ipopt_raises_keyboard_interrupt():
    proc = subprocess.Popen([sys.executable, "-c", SCRIPT], cwd=ROOT, stderr=subprocess.PIPE, text=True)
    seen, lines = 0, []
    while seen < 2 and (line := proc.stderr.readline()):
        lines.append(line)
        # the second one: the bilevel solve's last stage (eps = 0), its longest IPOPT call (about 1 s;
        # stage 8, 0.15 s, was missed under the load of the whole suite on a faster machine)
        seen += "IPOPT stage 11/11: eps=0" in line
    time.sleep(0.05)  # into the stage's IPOPT call (the marker is logged just before it)
    proc.send_signal(signal.SIGINT)
    lines.append(proc.stderr.read())
    proc.wait(timeout=120)
    output = "".join(lines)
    assert proc.returncode == 42, output
    assert "IPOPT stopped by the signal" in output and "plan " not in output
