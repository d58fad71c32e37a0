"""The `pivotspec` script and `python -m pivotspec`: signal handling first, then the command line.

The handler is installed before the command line (and whatever it imports) is loaded, so that
SIGINT or SIGTERM at any moment, start-up included, ends the command with exit code 130 or 143
and a one-line message instead of a traceback (pivotspec/interrupt.py). Nothing is written by an
interrupted command: run directories and certificates are only renamed into place when complete.
"""

from __future__ import annotations

import logging
import os
import signal
import sys

from pivotspec import interrupt


def _stopped(signum: int) -> None:
    """Say so and exit at once: the temporaries are already removed (by the `finally` blocks the
    exception came through), and tearing down CasADi's and Pyomo's objects would take seconds."""
    sys.stderr.write(f"pivotspec: interrupted by {signal.Signals(signum).name}: stopped, nothing written\n")
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(interrupt.Interrupted(signum).exit_code)


def _logging() -> None:
    """`PIVOTSPEC_LOG=info` prints progress (IPOPT stages, the check) on stderr."""
    level = os.environ.get("PIVOTSPEC_LOG", "").upper()
    if level in ("DEBUG", "INFO", "WARNING"):
        logging.basicConfig(level=level, format="pivotspec: %(message)s")


def main() -> None:
    """Run the command line under `interrupt.handling()`; a signal exits 128 + its number."""
    _logging()
    with interrupt.handling():
        try:
            from pivotspec.cli import main as cli_main

            cli_main()
        except interrupt.Interrupted as exc:
            _stopped(exc.signum)
        except SystemExit:
            raise
        except BaseException:
            if interrupt.received() is None:
                raise
            _stopped(interrupt.received())  # a native library turned the signal into its own error
