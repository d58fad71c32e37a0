"""Real `pivotspec` processes for the hardening tests (signals, pipes, memory limits)."""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PIVOTSPEC = [sys.executable, "-m", "pivotspec"]


def run_cli(*args: str, timeout: float = 120, **kwargs) -> subprocess.CompletedProcess:
    """`pivotspec ARGS` as a user runs it: a separate process, stdout and stderr to pipes (not a terminal)."""
    return subprocess.run(
        [*PIVOTSPEC, *args], check=False, cwd=ROOT, capture_output=True, text=True, timeout=timeout, **kwargs
    )


def tree_digest(folder: Path) -> dict[str, tuple[str, int]]:
    """Relative path -> (sha256 of the bytes, mode) of every file and folder under `folder`."""
    out = {}
    for path in sorted(folder.rglob("*")):
        key = str(path.relative_to(folder))
        data = path.read_bytes() if path.is_file() else b""
        out[key] = (hashlib.sha256(data).hexdigest(), os.stat(path).st_mode)
    return out


def spec_over(tmp: Path, name: str, base: str, body: str) -> Path:
    """A spec file in `tmp` that extends the shipped `base` (a path under specs/) with `body`."""
    path = tmp / f"{name}.yaml"
    path.write_text(f"pivotspec: 1\nextends: {ROOT / base}\nname: {name}\n{body}")
    return path
