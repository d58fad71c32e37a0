"""Issue 9 item 2: every input file is read bounded and typed (regular files only), exit 2, no traceback."""

from __future__ import annotations

import os
import resource
import time

import pytest
from hardening_support import ROOT, run_cli

#: address-space limit of the child: enough to import pivotspec, far too little to read /dev/zero for long
MEMORY_LIMIT = 1 << 30


def _limit_memory() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def test_validate_works_under_the_memory_limit():
    """The limit itself leaves room for a normal validate (else the next test would prove nothing)."""
    result = run_cli("validate", "specs/gear1-benchmark.yaml", preexec_fn=_limit_memory)
    assert result.returncode == 0, result.stderr


def test_validate_dev_zero_under_a_memory_limit_exits_2_quickly():
    start = time.perf_counter()
    result = run_cli("validate", "/dev/zero", preexec_fn=_limit_memory, timeout=60)
    elapsed = time.perf_counter() - start
    assert result.returncode == 2, result.stderr
    assert "/dev/zero:1:1: is a character device; expected a regular spec" in result.stderr
    assert "Traceback" not in result.stderr and "MemoryError" not in result.stderr
    assert elapsed < 30


@pytest.mark.parametrize("command", [["validate"], ["show"], ["check"], ["compile-solve", "--no-check"]])
def test_fifo_is_refused_without_blocking(tmp_path, command):
    fifo = tmp_path / "plan.json"
    os.mkfifo(fifo)  # no writer: a blocking open would hang forever
    result = run_cli(*command, str(fifo), timeout=60)
    assert result.returncode == 2, result.stderr
    assert "FIFO" in result.stderr and "Traceback" not in result.stderr


def test_directory_and_oversized_spec(tmp_path):
    result = run_cli("validate", str(tmp_path))
    assert result.returncode == 2 and "is a directory; expected a regular spec" in result.stderr
    big = tmp_path / "big.yaml"
    big.write_text("pivotspec: 1\n" + "# padding\n" * 200_000)
    result = run_cli("validate", str(big))
    assert result.returncode == 2 and "file is larger than 1048576 bytes" in result.stderr


def test_base_that_is_a_device(tmp_path):
    spec = tmp_path / "dev-base.yaml"
    spec.write_text("pivotspec: 1\nextends: /dev/zero\nname: dev-base\n")
    result = run_cli("validate", str(spec), preexec_fn=_limit_memory)
    assert result.returncode == 2 and "/dev/zero:1:1: is a character device" in result.stderr, result.stderr


def test_check_reads_plans_bounded(tmp_path):
    result = run_cli("check", "/dev/zero", preexec_fn=_limit_memory, timeout=60)
    assert result.returncode == 2 and "character device" in result.stderr, result.stderr
    big = tmp_path / "plan.json"
    with open(big, "wb") as fh:  # a sparse file larger than the 64 MiB cap: costs no disk
        fh.truncate((64 << 20) + 1)
    result = run_cli("check", str(big), preexec_fn=_limit_memory, timeout=60)
    assert result.returncode == 2 and "larger than" in result.stderr, result.stderr


def test_profile_that_is_a_device():
    result = run_cli(
        "compile-solve", str(ROOT / "specs/gear1-benchmark.yaml"), "--profile", "/dev/zero", preexec_fn=_limit_memory
    )
    assert result.returncode == 2 and "character device" in result.stderr, result.stderr


@pytest.mark.parametrize("command", ["replay", "report"])
@pytest.mark.parametrize("kind", ["fifo", "dev-zero", "deep-json"])
def test_run_directories_are_read_bounded(tmp_path, command, kind):
    """`replay` read plan.json whole, unbounded: a FIFO hung it, /dev/zero was a MemoryError; and
    JSON nested 100000 deep was a RecursionError traceback from `report`."""
    run = tmp_path / "run"
    run.mkdir()
    plan = run / "plan.json"
    if kind == "fifo":
        os.mkfifo(plan)
    elif kind == "dev-zero":
        plan.symlink_to("/dev/zero")
    else:
        plan.write_text("[" * 100_000 + "]" * 100_000)
    result = run_cli(command, str(run), preexec_fn=_limit_memory, timeout=60)
    assert result.returncode == 2, result.stderr
    expected = {
        "fifo": "is a FIFO (named pipe)",
        "dev-zero": "is a character device",
        "deep-json": "nested too deeply",
    }[kind]
    assert f"{plan}: " in result.stderr and expected in result.stderr, result.stderr
    assert "Traceback" not in result.stderr


def test_an_alias_bomb_in_a_solver_profile_is_refused_at_once(tmp_path):
    """safe_load built the shared lists in no time, then pydantic walked the 10^8 items of
    `ipopt.print_level` for minutes, deaf to Ctrl-C; the profile is now read as a spec is."""
    lines = ["name: bomb", "a: &a [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"{n}: &{n} [{', '.join(['*' + p] * 10)}]" for p, n in zip("abcdefg", "bcdefgh")]
    profile = tmp_path / "bomb.yaml"
    profile.write_text("\n".join(lines + ["ipopt:", "  print_level: *h", ""]))
    result = run_cli(
        "compile-solve",
        str(ROOT / "specs/peg1-benchmark.yaml"),
        "--profile",
        str(profile),
        "-o",
        str(tmp_path / "runs"),
        timeout=60,
    )
    assert result.returncode == 2, result.stderr
    assert f"{profile}:" in result.stderr and "alias bomb" in result.stderr and "Traceback" not in result.stderr
