"""Ctrl-C and SIGTERM for the ``biped`` command: a clean stop at any moment, start-up included.

A signal normally becomes a :class:`KeyboardInterrupt` raised in the Python code that runs next, so
that a learning run can say what it has saved and exit with status 130. That is unsafe while native
code is being loaded: an exception raised inside Numba's compiler or its cache loader (LLVM
callbacks) is swallowed as "ignored" and the command runs on as if never interrupted, or it frees
memory twice and aborts; one raised inside a C extension's initialisation (Pinocchio's Boost.Python
module runs Python source through the C API) makes the interpreter kill itself with SIGINT at exit,
status -2, after our clean message. So while any frame of the interrupted stack belongs to the
import machinery, Numba or llvmlite, :func:`on_interrupt` defers the interrupt: it asks again every
:data:`RECHECK_S` (a timer thread re-sends the signal to the main thread) and raises as soon as
the loading is over, which for a kernel loaded from Numba's cache is milliseconds. Loading that
goes on for longer than :data:`DEFER_LIMIT_S` (the imports at start-up, compiling kernels on a
fresh install) is not waited for: the process ends at once with status 130 and the same one-line
message. Nothing is lost that was saved: every file the package writes is written atomically
(:mod:`biped.atomic`), and a run's trials are saved as they finish.

This module imports only the standard library, so ``python -m biped`` can install the handler
before it loads anything heavy.
"""

from __future__ import annotations

import _thread
import os
import sys
import threading
import time
from types import FrameType

INTERRUPTED_EXIT_STATUS = 130
"""The shell's status for a command ended by SIGINT (128 + 2)."""

NATIVE_LOADING_MARKERS = ("<frozen importlib.", "/importlib/", "/numba/", "/llvmlite/")
"""Parts of a frame's file name that mark native code being imported, compiled or loaded."""

RECHECK_S = 0.01
"""How often a deferred interrupt asks again whether the loading is over (s)."""

DEFER_LIMIT_S = 0.5
"""How long an interrupt waits for loading to end before it ends the process at once (s)."""

_deferred_since_s: list[float] = []  # monotonic time of the interrupt being deferred, if any


def loading_native_code(frame: FrameType | None) -> bool:
    """Whether ``frame`` or any frame that called it imports a module or runs Numba or llvmlite.

    Parameters
    ----------
    frame : frame or None
        The innermost frame, as a signal handler receives it.
    """
    while frame is not None:
        name = frame.f_code.co_filename.replace("\\", "/")
        if any(marker in name for marker in NATIVE_LOADING_MARKERS):
            return True
        frame = frame.f_back
    return False


def on_interrupt(signum: int, frame: FrameType | None) -> None:
    """Signal handler for SIGINT and SIGTERM: raise, once no native code is loading.

    Raises
    ------
    KeyboardInterrupt
        When the interrupted code is not loading native code, so the command ends cleanly (exit
        130, with what was saved stated).
    """
    if not loading_native_code(frame):
        _deferred_since_s.clear()
        raise KeyboardInterrupt
    now_s = time.monotonic()
    if not _deferred_since_s:
        _deferred_since_s.append(now_s)
    if now_s - _deferred_since_s[0] < DEFER_LIMIT_S:
        timer = threading.Timer(RECHECK_S, _thread.interrupt_main, args=(signum,))
        timer.daemon = True
        timer.start()
        return
    _exit_now()


def _exit_now() -> None:
    """End the process with status 130 and the command's one line, skipping the shutdown."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, RuntimeError, ValueError):  # closed, or interrupted mid-write
            pass
    os.write(2, b"biped: interrupted\n")
    os._exit(INTERRUPTED_EXIT_STATUS)
