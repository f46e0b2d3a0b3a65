"""Numba's on-disk cache, kept in a directory named by the source of the package's kernels.

Numba stamps a cached kernel with its own source file's modification time and size, nothing
else. Our kernels inline kernels of other files (``step_kernel``'s physics into
``batch_kernel``, ``terrain``'s contact geometry into both) and freeze the module constants they
read (``terrain_sense.RISER_RISE_PER_RUN`` in ``footholds``) into their machine code at compile
time. So after an edit of ``terrain.py`` alone, Numba recompiled ``terrain``'s own kernels and
loaded ``batch_kernel``'s old machine code, which ran the old ground contact (seen in session
s27, after the feature-tracking contact landed: a checkout that had compiled the batch
simulator before walked it with the old contact under ``--batch N``).

:func:`configure` (called when :mod:`biped` is imported, before any kernel is compiled) points
Numba's cache at ``<base>/biped-<digest>``, where the digest is of the bytes of every module of
the package that a kernel can read (:func:`kernel_sources`): any edit of one of them gives a new
directory, so every kernel is compiled again from the edited source, once. ``<base>`` is the
user's ``NUMBA_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/biped/numba`` (``~/.cache/...``), else
the system's temporary directory if that is not writable. Directories of older digests are
left in place (a run started before an edit may still be using one); delete them freely.
"""

from __future__ import annotations

import hashlib
import os
import sys
import tempfile
from pathlib import Path

#: Subpackages with no kernel and nothing a kernel reads (reports, protocols, figures): their
#: edits do not change the digest. ``tests/test_numba_cache.py`` checks that no module with
#: kernels imports them.
UNKEYED_SUBPACKAGES = ("experiments", "viz")

#: The prefix of a cache directory's name; the rest is the digest's first 16 hex digits.
CACHE_PREFIX = "biped-"

PACKAGE_DIR = Path(__file__).resolve().parent


def kernel_sources(package_dir: Path = PACKAGE_DIR) -> list[Path]:
    """The modules whose bytes key the cache: every ``.py`` file under ``package_dir`` but
    those of :data:`UNKEYED_SUBPACKAGES`, sorted by their path relative to it."""
    return sorted(
        (
            path
            for path in package_dir.rglob("*.py")
            if path.relative_to(package_dir).parts[0] not in UNKEYED_SUBPACKAGES
        ),
        key=lambda path: path.relative_to(package_dir).as_posix(),
    )


def source_digest(package_dir: Path = PACKAGE_DIR) -> str:
    """SHA-256 over the relative path and bytes of each of :func:`kernel_sources`, as 16 hex
    digits: equal for equal sources wherever the package lies, different after any edit."""
    digest = hashlib.sha256()
    for path in kernel_sources(package_dir):
        name = path.relative_to(package_dir).as_posix().encode()
        data = path.read_bytes()
        digest.update(len(name).to_bytes(8, "little") + name)
        digest.update(len(data).to_bytes(8, "little") + data)
    return digest.hexdigest()[:16]


def _writable(directory: Path) -> bool:
    try:
        directory.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=directory):
            pass
    except OSError:
        return False
    return True


def cache_base() -> Path:
    """Where the digest's directories go (see the module's docstring). A ``NUMBA_CACHE_DIR``
    that is already one of ours (a worker started by a biped process inherits it) counts as
    its parent."""
    user = os.environ.get("NUMBA_CACHE_DIR", "")
    if user:
        path = Path(user).expanduser()
        return path.parent if path.name.startswith(CACHE_PREFIX) else path
    xdg = os.environ.get("XDG_CACHE_HOME", "")
    home = Path(xdg).expanduser() if xdg else Path.home() / ".cache"
    candidate = home / "biped" / "numba"
    if _writable(candidate):
        return candidate
    return Path(tempfile.gettempdir()) / "biped-numba-cache"


def configure(package_dir: Path = PACKAGE_DIR) -> Path:
    """Point Numba's cache at ``cache_base() / ("biped-" + source_digest(package_dir))`` and
    return that directory. Before Numba is imported this sets ``NUMBA_CACHE_DIR`` (read by
    Numba at import, and inherited by worker processes); after, ``numba.config.CACHE_DIR``
    (read when a kernel with ``cache=True`` is decorated, so it must run before the kernels'
    modules are imported)."""
    directory = cache_base() / (CACHE_PREFIX + source_digest(package_dir))
    os.environ["NUMBA_CACHE_DIR"] = str(directory)
    numba = sys.modules.get("numba")
    if numba is not None:
        numba.config.CACHE_DIR = str(directory)
    return directory
