"""Arrays to and from .npz files: written atomically, read without pickles.

A file is written to a temporary file in the destination's directory and moved over the
destination with :func:`os.replace`, so a reader sees either the old file or the complete new
one, never a half-written file (a crash or a full disk leaves the old file in place).
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Mapping
from pathlib import Path

import numpy as np


def save_npz(path: str | os.PathLike[str], arrays: Mapping[str, np.ndarray]) -> Path:
    """Write ``arrays`` to ``path`` (exactly that name, no suffix added), atomically.

    Returns the path written. Object arrays are refused, since reading them needs pickles.
    """
    path = Path(path)
    for name, value in arrays.items():
        if np.asarray(value).dtype == object:
            raise ValueError(f"array {name!r} has dtype object, which .npz cannot hold safely")
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as file:
            np.savez(file, **arrays)
            file.flush()
            os.fsync(file.fileno())
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return path


def load_npz(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Read every array of the .npz file at ``path`` into memory (pickles refused)."""
    with np.load(path, allow_pickle=False) as data:
        return {name: data[name] for name in data.files}


def with_prefix(prefix: str, arrays: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Return ``arrays`` with every name prefixed by ``prefix + "."``."""
    return {f"{prefix}.{name}": value for name, value in arrays.items()}


def without_prefix(prefix: str, arrays: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Return the arrays whose names start with ``prefix + "."``, the prefix removed."""
    start = f"{prefix}."
    return {name[len(start) :]: value for name, value in arrays.items() if name.startswith(start)}
