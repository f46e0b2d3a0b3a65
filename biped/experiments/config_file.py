"""Learning runs written as TOML files (``biped learn --config fig4.toml``).

A file holds the fields of :class:`~biped.tasks.twrl_config.TWRLConfig` at its top level, with
the same names and units, and optionally ``seed``::

    # The seed's Fig. 4: fixed start, with the stance-ankle local control.
    approximator = "cmac"
    learn = "end-position"
    ankle_control = true
    seed = 0

Fields left out keep their defaults. An unknown key or a bad value is a ``ValueError`` that
names the file and the key; the resolved config is what a run saves in its ``config.json``.
"""

from __future__ import annotations

import dataclasses
import os
import sys
from pathlib import Path

from biped.tasks.twrl_config import TWRLConfig
from biped.validation import check_seed

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

#: Keys of a config file besides the config's fields.
EXTRA_KEYS = ("seed",)


def read_config_file(path: str | os.PathLike[str]) -> tuple[TWRLConfig, int | None]:
    """The config and the seed (None if the file gives none) of a TOML file.

    Raises
    ------
    ValueError
        If the file is missing or not TOML, a key is unknown, or a value is invalid.
    """
    path = Path(path)
    return config_from_mapping(read_toml(path, "config file"), source=str(path))


def read_toml(path: str | os.PathLike[str], what: str) -> dict:
    """The table of the TOML file ``path``; ``what`` names the file in errors ("config file").

    Raises
    ------
    ValueError
        If the file is missing or not TOML.
    """
    path = Path(path)
    try:
        with path.open("rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise ValueError(f"{what} {path} does not exist") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise ValueError(f"{what} {path} is not valid TOML: {err}") from None


def config_from_mapping(data: dict, source: str = "config") -> tuple[TWRLConfig, int | None]:
    """The config and seed of an already parsed mapping (see :func:`read_config_file`)."""
    if not isinstance(data, dict):
        raise ValueError(f"{source}: a config is a table of keys, got {type(data).__name__}")
    names = {f.name for f in dataclasses.fields(TWRLConfig)}
    unknown = sorted(set(data) - names - set(EXTRA_KEYS))
    if unknown:
        raise ValueError(
            f"{source}: unknown key {', '.join(map(repr, unknown))}; "
            f"known keys: {', '.join(sorted(names | set(EXTRA_KEYS)))}"
        )
    fields = {k: v for k, v in data.items() if k in names}
    try:
        seed = data.get("seed")
        if seed is not None:
            seed = check_seed(seed)
        return TWRLConfig(**fields), seed
    except (TypeError, ValueError) as err:
        raise ValueError(f"{source}: {err}") from None


def config_to_toml(config: TWRLConfig, seed: int | None = None, comment: str = "") -> str:
    """A TOML text that :func:`read_config_file` reads back as ``config`` (and ``seed``)."""
    lines = [f"# {line}" for line in comment.splitlines()]
    for name, value in config.to_dict().items():
        lines.append(f"{name} = {_toml_value(value)}")
    if seed is not None:
        lines.append(f"seed = {seed}")
    return "\n".join(lines) + "\n"


def _toml_value(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return repr(value)
