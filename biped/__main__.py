"""``python -m biped`` and the ``biped`` script: the command, with a Ctrl-C at start-up caught.

Loading the command takes seconds (NumPy, Pinocchio, Numba's cached kernels); a Ctrl-C while it
loads ends it with status 130 and one line, like a Ctrl-C at any later moment. The handler is
installed before anything heavy is imported (:mod:`biped.interruption` says why it must not raise
while native code loads).
"""

from __future__ import annotations

import signal
import sys

from biped.interruption import on_interrupt


def main() -> int:
    """Load and run :func:`biped.cli.main`."""
    previous = signal.signal(signal.SIGINT, on_interrupt)
    try:
        from biped.cli import main as run_command
    except KeyboardInterrupt:
        print("biped: interrupted", file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGINT, previous)
    return run_command()


if __name__ == "__main__":
    sys.exit(main())
