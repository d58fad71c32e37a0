"""A local batch worker whose heartbeat fails (its scheduler, in the driver, is closing) prints no
traceback; a worker of an existing cluster with pivotspec's preload still reports it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).with_name("heartbeat_drop.py")
LOST = "Failed to communicate with scheduler during heartbeat"


def _drop_heartbeats(kind: str) -> str:
    """The workers' stderr while the scheduler drops one heartbeat of each of 2 workers."""
    result = subprocess.run([sys.executable, SCRIPT, kind], check=False, capture_output=True, text=True, timeout=180)
    assert result.returncode == 0 and result.stdout.strip() == "dropped 2", result.stdout + result.stderr
    return result.stderr


@pytest.mark.parametrize("kind", ["local", "existing"])
def test_a_dropped_heartbeat_is_logged_only_outside_the_drivers_cluster(kind):
    stderr = _drop_heartbeats(kind)
    if kind == "local":
        assert LOST not in stderr and "Traceback" not in stderr, stderr
    else:
        assert stderr.count(LOST) == 2, stderr
