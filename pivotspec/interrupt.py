"""SIGINT and SIGTERM as a clean stop of the `pivotspec` command (a leaf: standard library only).

`handling()` (entered by the `pivotspec` script before anything else is imported) installs a
handler for both signals. Outside native code the handler raises `Interrupted` at once, like
Ctrl-C's KeyboardInterrupt, but as its own type so that no `except Exception` (CasADi's, CVXPY's,
a fallback's) can swallow it and carry on. Inside `deferred()` (an IPOPT solve) it only records
the signal: IPOPT's intermediate callback (`stop_requested`) then ends the solve at its next
iteration, and `deferred()` raises `Interrupted` when the native call returns, so a stopped solve
never continues into the next homotopy stage nor becomes a plan. `check()` raises it at the safe
points in between (stages, the check, before a run directory is swapped into place).

Without `handling()` (pivotspec used as a library, a notebook) Python's own KeyboardInterrupt
applies, except inside `deferred()`: there SIGINT is borrowed for the native call (CasADi would
otherwise swallow the KeyboardInterrupt and report a failed stage, and the homotopy would go on),
IPOPT is stopped the same way and KeyboardInterrupt is raised when it returns.
"""

from __future__ import annotations

import multiprocessing
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TypedDict

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class _State(TypedDict):
    installed: bool  # our handler is installed (`handling`)
    borrowed: bool  # `deferred` installed it for its block
    signum: int | None  # the signal received, if any
    deferred: int  # depth of nested `deferred` blocks


_state: _State = {"installed": False, "borrowed": False, "signum": None, "deferred": 0}


class Interrupted(BaseException):
    """The run was stopped by a signal; nothing of it was written. `signum` says which."""

    def __init__(self, signum: int):
        self.signum = signum
        super().__init__(f"interrupted by {signal.Signals(signum).name}")

    @property
    def exit_code(self) -> int:
        """128 + the signal number (130 for SIGINT, 143 for SIGTERM), as a shell reports it."""
        return 128 + self.signum


def _handler(signum: int, frame) -> None:
    if _state["signum"] is None:
        _state["signum"] = signum
    if not _state["deferred"]:
        raise Interrupted(signum)


def received() -> int | None:
    """The signal number received since `handling()` started, or None."""
    return _state["signum"]


def stop_requested() -> bool:
    """Whether a long native computation (IPOPT) should end now."""
    return (_state["installed"] or _state["borrowed"]) and _state["signum"] is not None


def check() -> None:
    """Raise `Interrupted` if a signal came (a safe point between two pieces of work)."""
    if stop_requested():
        signum = _state["signum"]
        assert signum is not None  # what stop_requested says
        raise Interrupted(signum)


@contextmanager
def handling() -> Iterator[None]:
    """Install the handler for SIGINT and SIGTERM for the duration (main thread only; else a no-op)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.signal(s, _handler) for s in SIGNALS}
    _state.update({"installed": True, "signum": None, "deferred": 0})
    try:
        yield
    finally:
        for s, old in previous.items():
            signal.signal(s, old)
        _state["installed"] = False


@contextmanager
def deferred(raise_after: bool = True) -> Iterator[None]:
    """Inside, a signal is only recorded (native code must not see a Python exception); after, with
    `raise_after`, `Interrupted` is raised if one came, else the block counts as having finished
    before the signal (used for the rename that puts a complete run directory in place)."""
    borrow = (
        not _state["installed"] and not _state["deferred"] and threading.current_thread() is threading.main_thread()
        and signal.getsignal(signal.SIGINT) is signal.default_int_handler
    )  # fmt: skip
    if borrow:
        previous = signal.signal(signal.SIGINT, _handler)
        _state.update({"borrowed": True, "signum": None})
    _state["deferred"] += 1
    try:
        yield
    finally:
        _state["deferred"] -= 1
        if borrow:
            signal.signal(signal.SIGINT, previous)
            _state["borrowed"] = False
    if borrow and _state["signum"] is not None:
        _state["signum"] = None
        raise KeyboardInterrupt
    if raise_after:
        check()


def fork_by_default() -> None:
    """The initializer of a spawned process pool: fork becomes its processes' own start method.

    Under spawn, a `multiprocessing.Lock()` made in them (Pyomo makes one at import) is a named
    semaphore registered with the parent's resource tracker, and a process stopped by `terminate()`
    never unregisters it: the tracker then warns of "leaked semaphore objects" after a Ctrl-C.
    Defined in this leaf, so that unpickling it in a new process imports no Pyomo before it runs.
    """
    multiprocessing.set_start_method("fork", force=True)
