"""A finished command ends without the interpreter's teardown (pivotspec/launch.py `_finished`), and
still exits as Python would: its exit code, its whole output, its exit handlers, its threads; output
the system refuses (a full disk) is one line and exit 1, not a traceback."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from hardening_support import PIVOTSPEC, ROOT, run_cli

from pivotspec.spec.schema import json_schema


def _launch(prelude: str, *args: str) -> subprocess.CompletedProcess:
    """`pivotspec ARGS` through `pivotspec.launch.main`, after `prelude` ran in the same process."""
    code = (
        f"import sys\n{prelude}\nsys.argv = ['pivotspec', *{list(args)!r}]\nfrom pivotspec.launch import main\nmain()\n"
    )
    return subprocess.run(
        [sys.executable, "-c", code], check=False, capture_output=True, text=True, cwd=ROOT, timeout=120
    )


def test_exit_codes_are_the_commands():
    assert run_cli("validate", "specs/gear1-benchmark.yaml").returncode == 0
    bad = run_cli("validate", "specs/no-such-spec.yaml")
    assert bad.returncode == 2 and "file not found" in bad.stdout + bad.stderr
    assert run_cli("no-such-command").returncode == 2


def test_a_large_output_is_whole_through_a_pipe():
    result = run_cli("schema")  # 37 kB through a pipe: all of it flushed before the exit
    assert result.returncode == 0
    assert json.loads(result.stdout) == json_schema()


def test_exit_handlers_run(tmp_path):
    mark = tmp_path / "atexit"
    result = _launch(
        f"import atexit, pathlib\natexit.register(pathlib.Path({str(mark)!r}).write_text, 'ran')",
        "validate",
        "specs/gear1-benchmark.yaml",
    )
    assert result.returncode == 0, result.stderr
    assert mark.read_text() == "ran"


def test_a_running_thread_is_waited_for(tmp_path):
    mark = tmp_path / "thread"
    prelude = (
        "import pathlib, threading, time\n"
        f"threading.Thread(target=lambda: (time.sleep(1.0), pathlib.Path({str(mark)!r}).write_text('done'))).start()"
    )
    result = _launch(prelude, "validate", "specs/no-such-spec.yaml")
    assert result.returncode == 2, result.stderr
    assert mark.read_text() == "done"  # the normal exit, which joins the thread, not the fast one


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full (Linux)")
@pytest.mark.parametrize("args", [("--help",), ("schema",), ("validate", "specs/gear1-benchmark.yaml")])
def test_output_to_a_full_disk_is_one_line_and_exit_1(args):
    with open("/dev/full", "w") as full:  # every write fails with ENOSPC, as on a full disk
        result = subprocess.run(
            [*PIVOTSPEC, *args], check=False, cwd=ROOT, stdout=full, stderr=subprocess.PIPE, text=True, timeout=120
        )
    assert result.returncode == 1
    assert result.stderr == "pivotspec: cannot write: No space left on device (errno 28)\n"  # it was a traceback
