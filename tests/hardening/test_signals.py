"""Issue 9 item 1: SIGINT/SIGTERM stop a real `pivotspec compile-solve` at any stage, exit 130/143,
write nothing and leave an existing run directory byte-identical; an uncertified rerun never
replaces a certified run."""

from __future__ import annotations

import os
import queue
import signal
import subprocess
import threading
import time
from pathlib import Path

import psutil
import pytest
from hardening_support import PIVOTSPEC, ROOT, run_cli, tree_digest

SPEC = str(ROOT / "specs/gear1-bilevel-mass.yaml")
#: "about a second" from the signal to the exit (measured: 0.02-0.17 s with a load average of 10 on 2 cores)
LATENCY = 1.5


@pytest.fixture(scope="module")
def certified_run(tmp_path_factory):
    """A parent folder holding one complete, certified run of SPEC (the run the interrupts must not touch)."""
    out = tmp_path_factory.mktemp("runs")
    result = run_cli("compile-solve", SPEC, "--out", str(out), timeout=600)
    assert result.returncode == 0, result.stderr
    return out


def _lines(stream, sink: queue.Queue) -> None:
    for line in stream:
        sink.put(line)
    sink.put(None)


def _handles_sigterm(pid: int) -> bool:
    """Whether the process catches SIGTERM yet (pivotspec's handler is installed: /proc's SigCgt mask)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    caught = int(next(line.split()[1] for line in status.splitlines() if line.startswith("SigCgt:")), 16)
    return bool(caught >> (signal.SIGTERM - 1) & 1)


def interrupt_run(out, sig: int, marker: str | None, occurrence: int = 1, delay: float = 0.0):
    """Start `compile-solve SPEC --out out`, wait for the `occurrence`-th progress line holding
    `marker` (PIVOTSPEC_LOG=info; without one: for the handler, i.e. during start-up) and `delay`
    s more, send `sig`; (exit code, stderr, seconds to exit)."""
    env = {**os.environ, "PIVOTSPEC_LOG": "info"}
    proc = subprocess.Popen(
        [*PIVOTSPEC, "compile-solve", SPEC, "--out", str(out)],
        cwd=ROOT,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    lines: queue.Queue = queue.Queue()
    threading.Thread(target=_lines, args=(proc.stderr, lines), daemon=True).start()
    seen, stderr = 0, []
    deadline = time.monotonic() + 300
    while marker is None and not _handles_sigterm(proc.pid):
        assert proc.poll() is None and time.monotonic() < deadline
        time.sleep(0.005)
    while marker is not None and seen < occurrence:
        line = lines.get(timeout=max(deadline - time.monotonic(), 0.1))
        assert line is not None, f"process ended before {marker!r}:\n{''.join(stderr)}"
        stderr.append(line)
        seen += marker in line
    time.sleep(delay)
    sent = time.monotonic()
    proc.send_signal(sig)
    code = proc.wait(timeout=60)
    elapsed = time.monotonic() - sent
    while (line := lines.get(timeout=10)) is not None:
        stderr.append(line)
    return code, "".join(stderr), elapsed


@pytest.mark.parametrize(
    "moment, sig, marker, occurrence, delay, code",
    [
        ("start-up", signal.SIGINT, None, 1, 0.0, 130),
        ("first IPOPT stage", signal.SIGTERM, "IPOPT stage 2/", 1, 0.0, 143),
        ("bilevel IPOPT", signal.SIGINT, "IPOPT stage 8/10", 1, 0.05, 130),
        ("selection IPOPT", signal.SIGINT, "IPOPT stage 3/7", 1, 0.0, 130),
        # the stacked check takes about 0.5 s: the signal lands early in it
        ("check", signal.SIGINT, "check: re-solving", 1, 0.05, 130),
    ],
)
def test_signal_stops_the_run_and_writes_nothing(certified_run, moment, sig, marker, occurrence, delay, code):
    before = tree_digest(certified_run)
    exit_code, stderr, elapsed = interrupt_run(certified_run, sig, marker, occurrence, delay)
    assert exit_code == code, stderr
    assert f"interrupted by {signal.Signals(sig).name}: stopped, nothing written" in stderr
    assert "Traceback" not in stderr and "KeyboardInterrupt" not in stderr
    print(f"{moment}: {elapsed:.2f} s from the signal to the exit")
    assert elapsed < LATENCY, f"{moment}: {elapsed:.2f} s from the signal to the exit"
    assert tree_digest(certified_run) == before  # same files, bytes and modes; no temporaries left
    if moment == "start-up":
        assert "IPOPT stage" not in stderr
    if moment == "bilevel IPOPT":  # cut by the intermediate callback (stages of ~0.2 s), not run on to a plan
        assert "IPOPT stopped by the signal: User_Requested_Stop" in stderr, stderr


def test_uncertified_rerun_is_written_beside_the_certified_run(certified_run, tmp_path):
    (run_dir,) = [p for p in certified_run.iterdir() if not p.name.startswith(".")]
    before = tree_digest(run_dir)
    result = run_cli("compile-solve", SPEC, "--out", str(certified_run), "--no-check", timeout=600)
    assert result.returncode == 0, result.stderr
    assert f"kept the certified run {run_dir}" in result.stderr
    beside = run_dir.with_name(run_dir.name + ".uncertified")
    assert beside.is_dir() and (beside / "plan.json").is_file() and not (beside / "certificate.json").exists()
    assert tree_digest(run_dir) == before


def _starts_with_pyomo(main: psutil.Process) -> list:
    """The spawned start processes of `main` that have loaded CasADi (so Pyomo, imported first, too)."""

    def loaded(p: psutil.Process) -> bool:
        try:
            return "spawn_main" in " ".join(p.cmdline()) and "casadi" in Path(f"/proc/{p.pid}/maps").read_text()
        except (OSError, psutil.Error):  # it ended meanwhile
            return False

    return [p for p in main.children() if loaded(p)]


def test_a_signal_during_multistart_leaves_no_leaked_semaphores(tmp_path):
    # the starts are spawned processes, stopped by terminate(): a named semaphore made in them would
    # stay registered with the resource tracker, which then warns of "leaked semaphore objects"
    proc = subprocess.Popen(
        [
            *PIVOTSPEC,
            "compile-solve",
            str(ROOT / "specs/gear2-bilevel-com.yaml"),
            "--profile",
            "multistart",
            "--no-figures",
            "--out",
            str(tmp_path),
        ],
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    main = psutil.Process(proc.pid)
    deadline = time.monotonic() + 300
    while len(_starts_with_pyomo(main)) < 2:
        assert proc.poll() is None and time.monotonic() < deadline, "the starts did not begin"
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "stopped, nothing written" in stderr and "leaked" not in stderr, stderr
    assert list(tmp_path.iterdir()) == []
