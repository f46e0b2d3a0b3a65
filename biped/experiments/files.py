"""Atomic text, JSON and CSV files: a temporary file in the same folder, then ``os.replace``.

A reader (or a resumed run) sees either the old file or the complete new one, never half of it.
"""

from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Iterable, Sequence
from pathlib import Path

from biped.atomic import write_atomically


def write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` to ``path`` atomically; return the path."""
    data = text.encode("utf-8")
    return write_atomically(path, lambda file: file.write(data))


def write_json(path: str | os.PathLike[str], data: object) -> Path:
    """Write ``data`` as indented JSON, atomically."""
    return write_text(path, json.dumps(data, indent=2) + "\n")


def read_json(path: str | os.PathLike[str]) -> object:
    """Read a JSON file.

    Raises
    ------
    ValueError
        Naming the file, if it is not UTF-8 JSON (empty, truncated, binary).
    OSError
        If it cannot be read (missing, a directory, no permission).
    """
    try:
        return json.loads(Path(path).read_bytes().decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as err:
        raise ValueError(f"{path}: not a JSON file ({err})") from None


def write_csv(
    path: str | os.PathLike[str], header: Sequence[str], rows: Iterable[Sequence[object]]
) -> Path:
    """Write a CSV table with ``header``, atomically."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    return write_text(path, buffer.getvalue())


#: What a config field that result files written before it existed lack stood for.
OLD_CONFIG_DEFAULTS = {"terrain": "flat", "controller_terrain_knowledge": "none"}


def same_config_fields(a: dict, b: dict, fields: Sequence[str]) -> bool:
    """Whether the configs ``a`` and ``b`` (``TWRLConfig.to_dict()``, as a result file holds
    them) agree on ``fields``; a field a file lacks counts as :data:`OLD_CONFIG_DEFAULTS` has
    it (None if not there)."""
    return all(
        a.get(f, OLD_CONFIG_DEFAULTS.get(f)) == b.get(f, OLD_CONFIG_DEFAULTS.get(f)) for f in fields
    )
