"""Atomic file writes: a temporary file in the destination's folder, then ``os.replace``.

A reader sees either the old file or the complete new one, never half of it. The new file gets
the mode any ordinary ``open()`` would give it (0666 less the umask), not ``mkstemp``'s 0600. The
temporary is named ``.NAME.*.tmp``; an interrupted write removes it, and one left by a process
killed outright is removed by :func:`remove_stale_temporaries` (run directories do this when a
run claims them).
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import BinaryIO


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_atomically(path: str | os.PathLike[str], write: Callable[[BinaryIO], None]) -> Path:
    """Call ``write(file)`` on a temporary binary file, then move it over ``path``.

    Returns the path written. On any exception (Ctrl-C included) the temporary is removed and
    ``path`` is left as it was.
    """
    path = Path(path)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as file:
            write(file)
            file.flush()
            os.fchmod(file.fileno(), 0o666 & ~_umask())
            os.fsync(file.fileno())
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return path


def is_temporary(path: Path, names: Iterable[str]) -> bool:
    """True if ``path`` is a temporary of :func:`write_atomically` for one of ``names``."""
    return path.name.endswith(".tmp") and any(path.name.startswith(f".{name}.") for name in names)


def remove_stale_temporaries(folder: Path, names: Iterable[str]) -> list[Path]:
    """Remove the temporaries of ``names`` in ``folder`` (no writer may be running); list them."""
    names = tuple(names)
    stale = [p for p in folder.iterdir() if p.is_file() and is_temporary(p, names)]
    for p in stale:
        p.unlink(missing_ok=True)
    return stale
