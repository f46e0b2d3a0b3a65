"""Progress of long work on the terminal: one line that updates, and a summary at the end.

On a terminal the line is rewritten in place; into a file or a pipe (a CI log) one line is
written every ``every`` updates instead, so logs stay short. ``quiet`` silences it.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO


def format_duration(seconds: float) -> str:
    """``83.4`` -> ``"1:23"``; ``3725`` -> ``"1:02:05"``."""
    seconds = int(round(seconds))
    hours, rest = divmod(seconds, 3600)
    minutes, secs = divmod(rest, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}" if hours else f"{minutes}:{secs:02d}"


class TrialProgress:
    """A progress line for trials of a learning run.

    Parameters
    ----------
    total : int
        The trial limit (the bar's full length).
    goal_s : float
        The walking time that ends learning (s).
    label : str
        What runs (robot, approximator, seed).
    stream : file, optional
        Where to write; standard error by default.
    quiet : bool
        Write nothing.
    every : int
        Off a terminal, write one line every ``every`` trials.
    """

    def __init__(
        self,
        total: int,
        goal_s: float,
        label: str = "",
        stream: TextIO | None = None,
        quiet: bool = False,
        every: int = 10,
    ) -> None:
        self.total = max(int(total), 1)
        self.goal_s = float(goal_s)
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.quiet = quiet
        self.every = max(int(every), 1)
        self.best_s = 0.0
        self.start = time.perf_counter()
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())

    def line(self, trial: int, walk_s: float, width: int = 20) -> str:
        """The progress line after ``trial`` walked ``walk_s``."""
        self.best_s = max(self.best_s, walk_s)
        filled = min(width, round(width * trial / self.total))
        bar = "#" * filled + "-" * (width - filled)
        elapsed = format_duration(time.perf_counter() - self.start)
        head = f"{self.label} " if self.label else ""
        return (
            f"{head}[{bar}] trial {trial}/{self.total}: walked {walk_s:6.1f} s, "
            f"best {self.best_s:6.1f} / {self.goal_s:g} s, {elapsed} elapsed"
        )

    def update(self, trial: int, walk_s: float) -> None:
        """Report one finished trial."""
        text = self.line(trial, walk_s)
        if self.quiet:
            return
        if self._tty:
            self.stream.write("\r\x1b[2K" + text)
            self.stream.flush()
        elif trial % self.every == 0 or trial == 1:
            self.stream.write(text + "\n")
            self.stream.flush()

    def finish(self, summary: str) -> None:
        """End the progress line and write the one-line summary."""
        if self.quiet:
            return
        if self._tty:
            self.stream.write("\n")
        self.stream.write(summary + "\n")
        self.stream.flush()


def note(message: str, quiet: bool = False, stream: TextIO | None = None) -> None:
    """A one-line message for a person (for example: the first run compiles the kernels)."""
    if not quiet:
        print(message, file=stream if stream is not None else sys.stderr, flush=True)
