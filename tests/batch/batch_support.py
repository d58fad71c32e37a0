"""Helpers of the batch tests: run `pivotspec batch` as a user does (a real process), read what it wrote,
and find its processes (driver -> Dask worker processes -> solver processes)."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil

ROOT = Path(__file__).resolve().parents[2]
SPECS = ROOT / "specs"
PEGS = sorted(SPECS.glob("peg*.yaml"))
PIVOTSPEC = [sys.executable, "-m", "pivotspec"]
HIDDEN_OK = {".batch.lock"}  # the batch folder's lock file; every other hidden entry is a leftover


def batch(*args, timeout: float = 600, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    """`pivotspec batch ARGS...` to completion."""
    return subprocess.run(
        [*PIVOTSPEC, "batch", *map(str, args)], check=False, capture_output=True, text=True, timeout=timeout, cwd=cwd
    )


def start_batch(*args, cwd: Path = ROOT) -> subprocess.Popen:
    """`pivotspec batch ARGS...` in the background (its own session, so a test can clean up after it)."""
    return subprocess.Popen(
        [*PIVOTSPEC, "batch", *map(str, args)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=cwd,
        start_new_session=True,
    )


def summary(folder: Path) -> tuple[list[dict], dict]:
    """(summary.csv rows as strings, summary.json)."""
    with open(folder / "summary.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    return rows, json.loads((folder / "summary.json").read_text())


def complete_runs(folder: Path) -> list[Path]:
    """Run directories whose run.json says complete."""
    if not folder.is_dir():
        return []
    return [d for d in folder.iterdir() if d.is_dir() and not d.name.startswith(".") and (d / "run.json").is_file()]


def leftovers(folder: Path) -> list[str]:
    """Hidden entries (temporary run directories, temporary summary files) left in a batch folder."""
    return sorted(p.name for p in folder.iterdir() if p.name.startswith(".") and p.name not in HIDDEN_OK)


def wait_for(condition, timeout: float, what: str, poll: float = 0.05):
    """Poll `condition()` until it returns something truthy; fail the test after `timeout` s."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = condition()
        if value:
            return value
        time.sleep(poll)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def descendants(pid: int) -> list[psutil.Process]:
    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


def _cmdline(proc: psutil.Process) -> str:
    try:
        return " ".join(proc.cmdline())
    except psutil.Error:
        return ""


def running(pid: int, command: str) -> list[psutil.Process]:
    """The live processes under the driver `pid` whose command line contains `command`."""
    return [p for p in descendants(pid) if command in _cmdline(p) and p.status() != psutil.STATUS_ZOMBIE]


def solver_processes(pid: int) -> list[psutil.Process]:
    """The live solver processes under the driver `pid`."""
    return running(pid, "pivotspec.batch.solver")


def busy(proc: psutil.Process, window: float = 0.5) -> bool:
    """Whether a process uses the CPU (a solver running a spec, not one blocked waiting for the next;
    any use counts: on a loaded machine a running solver may get a small share of a core)."""
    try:
        before = sum(proc.cpu_times()[:2])
        time.sleep(window)
        return sum(proc.cpu_times()[:2]) - before >= 0.02
    except psutil.NoSuchProcess:
        return False


def wait_gone(procs: list[psutil.Process], timeout: float) -> list[psutil.Process]:
    """Wait for processes to exit; return (and kill) those still alive after `timeout` s."""
    _, alive = psutil.wait_procs(procs, timeout=timeout)
    for p in alive:
        try:
            p.kill()
        except psutil.NoSuchProcess:
            pass
    return alive


def stop_session(proc: subprocess.Popen) -> None:
    """Kill what is left of a background batch (its whole session) at the end of a test."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)  # the group the test started: the driver's pid is its id
    except ProcessLookupError:
        pass
    proc.wait(timeout=30)
