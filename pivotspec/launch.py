"""The `pivotspec` script and `python -m pivotspec`: signal handling first, then the command line.

The handler is installed before the command line (and whatever it imports) is loaded, so that
SIGINT or SIGTERM at any moment, start-up included, ends the command with exit code 130 or 143
and a one-line message instead of a traceback (pivotspec/interrupt.py). Nothing is written by an
interrupted command: run directories and certificates are only renamed into place when complete.
A finished command ends as soon as its output is flushed and its exit handlers ran (`_finished`),
and output the system refuses (a full disk) is one line, not a traceback (`_cannot_write`). A
reader that goes away (`| head`) drops the rest of the output and changes nothing else: the command
runs to its end and keeps its exit code (`_ReaderMayLeave`).
"""

from __future__ import annotations

import atexit
import errno
import logging
import os
import signal
import sys
import threading

from pivotspec import interrupt


def _stopped(signum: int) -> None:
    """Say so and exit at once: the temporaries are already removed (by the `finally` blocks the
    exception came through), and tearing down CasADi's and Pyomo's objects would take seconds."""
    sys.stderr.write(f"pivotspec: interrupted by {signal.Signals(signum).name}: stopped, nothing written\n")
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(interrupt.Interrupted(signum).exit_code)


#: a write the system refuses for good: a full disk or quota (`> /dev/full`), a file too large, a failed device
_CANNOT_WRITE = {errno.ENOSPC, errno.EDQUOT, errno.EFBIG, errno.EIO}


def _cannot_write(exc: OSError) -> None:
    """Say so in one line and exit 1 (the temporaries are already removed, as for a signal)."""
    try:
        sys.stderr.write(f"pivotspec: cannot write: {exc.strerror} (errno {exc.errno})\n")
        sys.stderr.flush()
    except OSError:  # stderr is the full disk too: the exit code has to say it
        pass
    os._exit(1)


class _ReaderMayLeave:
    """sys.stdout or sys.stderr, where a reader that went away (`| head -1`) gets nothing more and
    the command goes on. Without it the first write after the reader left raised BrokenPipeError,
    and Click ended the command with exit 1: a batch whose variants all certified, or `validate`
    of a bad spec (2), said 1 under `set -o pipefail`."""

    def __init__(self, stream):
        self._stream = stream

    @classmethod
    def around(cls, fd: int, stream):
        """The stream of descriptor `fd`; one that was closed at the start (`>&-`, Python's None)
        becomes /dev/null, as a reader gone at once, so that children inherit an open descriptor."""
        if stream is None:
            null = os.open(os.devnull, os.O_WRONLY)  # the lowest free descriptor: `fd` if it alone is closed
            if null != fd:
                os.dup2(null, fd)
                os.close(null)
            stream = open(fd, "w", closefd=False)  # noqa: SIM115 - the stream outlives this call: the caller owns it
        return cls(stream)

    def write(self, text: str) -> int:
        try:
            return self._stream.write(text)
        except BrokenPipeError:
            self._to_devnull()
            return len(text)

    def flush(self) -> None:
        try:
            self._stream.flush()
        except BrokenPipeError:
            self._to_devnull()

    def _to_devnull(self) -> None:
        """Point the descriptor at /dev/null: what is still buffered, and all that follows, goes there."""
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, self._stream.fileno())
        os.close(null)

    def __getattr__(self, name: str):
        return getattr(self._stream, name)


def _finished(done: SystemExit) -> None:
    """End a finished command at once, with its exit code: its files are in place, its output is
    flushed and the exit handlers (logging's, multiprocessing's, Dask's) have run. What this
    skips is the interpreter's teardown of Pyomo's, CasADi's and CVXPY's objects: 0.25-0.35 s
    after the last line of a compile-solve (issue 15, docs/solve-benchmark.md). The normal exit
    where that is not safe: a thread still running, or no exit-handler runner (not CPython)."""
    run_exit_handlers = getattr(atexit, "_run_exitfuncs", None)
    others = [t for t in threading.enumerate() if t is not threading.main_thread() and not t.daemon]
    if run_exit_handlers is None or others:
        raise done
    signal.pthread_sigmask(signal.SIG_BLOCK, set(interrupt.SIGNALS))  # done: a signal can stop nothing now
    code = done.code
    if code is not None and not isinstance(code, int):  # SystemExit("message"): as Python does it
        sys.stderr.write(f"{code}\n")
        code = 1
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except OSError as exc:
            _cannot_write(exc)
    run_exit_handlers()
    os._exit(code or 0)


def _logging() -> None:
    """`PIVOTSPEC_LOG=info` prints progress (IPOPT stages, the check) on stderr."""
    level = os.environ.get("PIVOTSPEC_LOG", "").upper()
    if level in ("DEBUG", "INFO", "WARNING"):
        logging.basicConfig(level=level, format="pivotspec: %(message)s")


def main() -> None:
    """Run the command line under `interrupt.handling()`; a signal exits 128 + its number."""
    sys.stdout, sys.stderr = _ReaderMayLeave.around(1, sys.stdout), _ReaderMayLeave.around(2, sys.stderr)
    _logging()
    with interrupt.handling():
        try:
            from pivotspec.cli import main as cli_main

            cli_main()
        except interrupt.Interrupted as exc:
            _stopped(exc.signum)
        except SystemExit as done:
            _finished(done)
        except BaseException as exc:
            if (signum := interrupt.received()) is not None:
                _stopped(signum)  # a native library turned the signal into its own error
            if isinstance(exc, OSError) and exc.errno in _CANNOT_WRITE:
                _cannot_write(exc)
            raise
