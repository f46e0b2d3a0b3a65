"""Arrays to and from .npz files: written atomically, read without pickles.

A file is written to a temporary file in the destination's directory and moved over the
destination with :func:`os.replace`, so a reader sees either the old file or the complete new
one, never a half-written file (a crash or a full disk leaves the old file in place).
"""

from __future__ import annotations

import os
import zipfile
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from biped.atomic import write_atomically


def save_npz(path: str | os.PathLike[str], arrays: Mapping[str, np.ndarray]) -> Path:
    """Write ``arrays`` to ``path`` (exactly that name, no suffix added), atomically.

    Returns the path written. Object arrays are refused, since reading them needs pickles.
    """
    path = Path(path)
    for name, value in arrays.items():
        if np.asarray(value).dtype == object:
            raise ValueError(f"array {name!r} has dtype object, which .npz cannot hold safely")
    return write_atomically(path, lambda file: np.savez(file, **arrays))


def load_npz(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Read every array of the .npz file at ``path`` into memory (pickles refused).

    Raises
    ------
    ValueError
        Naming the file, if it is not a complete .npz archive of plain arrays (empty, truncated,
        random bytes, a lone .npy, or arrays that would need pickles to read).
    OSError
        If the file cannot be read at all (missing, a directory, no permission).
    """
    try:
        data = np.load(path, allow_pickle=False)
        if not isinstance(data, np.lib.npyio.NpzFile):
            raise ValueError("a single array, not an .npz archive")
        with data:
            return {name: data[name] for name in data.files}
    except (ValueError, EOFError, zipfile.BadZipFile, zipfile.LargeZipFile, KeyError) as err:
        reason = str(err) or type(err).__name__
        if "allow_pickle" in reason:  # numpy's advice would be to turn pickles on: never
            reason = "not an archive of plain arrays; reading it needs pickles, never loaded"
        raise ValueError(f"{path}: not a readable .npz file ({reason})") from None


def with_prefix(prefix: str, arrays: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Return ``arrays`` with every name prefixed by ``prefix + "."``."""
    return {f"{prefix}.{name}": value for name, value in arrays.items()}


def without_prefix(prefix: str, arrays: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Return the arrays whose names start with ``prefix + "."``, the prefix removed."""
    start = f"{prefix}."
    return {name[len(start) :]: value for name, value in arrays.items() if name.startswith(start)}
