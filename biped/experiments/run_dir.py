"""Run directories that nothing is lost in: named by the whole config, claimed before writing.

A learning run writes into a directory only if it is new, empty, or already a run of the same
config and seed (which it then resumes): never over a user's own files, nor over another run's.
While it runs it holds an exclusive lock on the directory's ``.lock`` file (``flock``, released
by the kernel when the process ends, however it ends), so two runs never write one directory at
once.

The default directory's name identifies the whole config: the readable
``runs/ROBOT_APPROXIMATOR_LEARN_seedSEED`` when every other field keeps its default (the
README's ``runs/spring-flamingo_cmac_end-position_seed0``), and that name followed by ``_`` and a
short hash of the fields that differ from their defaults otherwise. Hashing only the fields
that differ keeps a name stable when a later version adds fields with defaults.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from biped.atomic import is_temporary, remove_stale_temporaries
from biped.experiments.files import read_json
from biped.experiments.replay import parse_run_config
from biped.tasks.twrl_config import TWRLConfig

try:
    import fcntl
except ImportError:  # pragma: no cover - Windows: no advisory locks, the checks still hold
    fcntl = None  # type: ignore[assignment]

#: The files a run writes (their atomic writes' temporaries are ``.NAME.*.tmp``).
RUN_FILES = ("config.json", "trials.csv", "checkpoint.npz", "summary.json")
#: The lock file of a run directory.
LOCK_NAME = ".lock"
#: The fields the readable part of a default name shows.
NAMED_FIELDS = ("robot", "approximator", "learn")
#: Hexadecimal digits of the hash in a default name (32 bits: a collision needs ~65000 configs
#: of one robot, approximator, learn mode and seed, and would be refused, not overwritten).
HASH_DIGITS = 8


class RunDirRefused(ValueError):
    """A directory a run may not write into (in use, or holding something else)."""


def seed_run_dirs(root: str | os.PathLike[str]) -> list[Path]:
    """The ``seed-NNN`` run directories under ``root`` that hold an agent (a
    ``checkpoint.npz``), in seed order: one study variant's runs, as a sweep writes them."""
    return sorted(p for p in Path(root).glob("seed-*") if (p / "checkpoint.npz").exists())


def config_hash(config: TWRLConfig) -> str:
    """A short stable hash of the fields of ``config`` that differ from the defaults ("" if none).

    The fields of :data:`NAMED_FIELDS` are left out: the readable part of the name shows them.
    """
    # The defaults of the same robot: a 3D robot's record has fields a planar one leaves out.
    defaults = TWRLConfig(robot=config.robot).to_dict()
    changed = {
        name: value
        for name, value in config.to_dict().items()
        if name not in NAMED_FIELDS and value != defaults.get(name)
    }
    if not changed:
        return ""
    text = json.dumps(changed, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:HASH_DIGITS]


def default_run_dir(config: TWRLConfig, seed: int, root: str | os.PathLike[str] = "runs") -> Path:
    """The default run directory of ``config`` and ``seed`` (see the module)."""
    name = f"{config.robot}_{config.approximator}_{config.learn}_seed{seed}"
    digest = config_hash(config)
    return Path(root) / (f"{name}_{digest}" if digest else name)


def default_run_dirs(
    config: TWRLConfig, seed: int, root: str | os.PathLike[str] = "runs", n: int = 100
) -> Iterator[Path]:
    """The default directory, then ``NAME-2``, ``NAME-3``, ... for when it is taken."""
    base = default_run_dir(config, seed, root)
    yield base
    for i in range(2, n + 1):
        yield base.with_name(f"{base.name}-{i}")


def _lock(path: Path) -> int:
    fd = os.open(path / LOCK_NAME, os.O_RDWR | os.O_CREAT, 0o666)
    if fcntl is None:  # pragma: no cover
        return fd
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(fd)
        raise RunDirRefused(f"{path} is in use by another run; use another directory") from None
    return fd


def _check_contents(path: Path, config: TWRLConfig, seed: int) -> None:
    """Refuse a directory that is neither empty nor a run of ``config`` and ``seed``."""
    entries = [p for p in path.iterdir() if p.name != LOCK_NAME and not is_temporary(p, RUN_FILES)]
    if not entries:
        return
    saved_path = path / "config.json"
    if not saved_path.is_file():
        names = ", ".join(sorted(p.name for p in entries)[:5])
        raise RunDirRefused(
            f"{path} is not empty and not a run directory (it holds {names}); "
            "give a new or empty directory"
        )
    saved_config, saved_seed = parse_run_config(read_json(saved_path), saved_path)
    if saved_config != config or saved_seed != seed:
        differ = [
            f.name
            for f in dataclasses.fields(TWRLConfig)
            if getattr(saved_config, f.name) != getattr(config, f.name)
        ]
        what = f"config ({', '.join(differ)} differ)" if differ else f"seed ({saved_seed})"
        raise RunDirRefused(
            f"{path} holds a run of another {what}; give a new or empty directory "
            f"(or `biped learn --resume {path}` to continue that run)"
        )


@contextmanager
def claim_run_dir(path: str | os.PathLike[str], config: TWRLConfig, seed: int) -> Iterator[Path]:
    """Create or check ``path`` for a run of ``config`` and ``seed``, and hold its lock.

    Temporaries left by a process killed while writing are removed once the lock is held.

    Raises
    ------
    RunDirRefused
        If another process holds the lock, or the directory holds anything but an earlier run
        of the same config and seed. A directory refused for its contents is left untouched:
        they are checked before the lock file is made, and again once it is held.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise RunDirRefused(f"{path} is a file, not a directory")
    if path.is_dir():
        _check_contents(path, config, seed)
    path.mkdir(parents=True, exist_ok=True)
    fd = _lock(path)
    try:
        _check_contents(path, config, seed)  # again: another run may have claimed it meanwhile
        remove_stale_temporaries(path, RUN_FILES)
        yield path
    finally:
        os.close(fd)  # closing the descriptor releases the lock


def recorded_physics(physics: str | None) -> str | None:
    """What a run of ``physics`` records ("batch"; None for the single simulator's results:
    a lone run's, or a stack's, which are the same bit for bit)."""
    return "batch" if physics == "batch" else None


def check_physics(run_dir: str | os.PathLike[str], physics: str | None) -> None:
    """Refuse to resume the run in ``run_dir`` on physics other than it was learned on.

    Raises
    ------
    ValueError
        If its ``config.json`` records another physics (a run learned in lockstep on the
        batch simulator records ``"physics": "batch"``: :mod:`biped.experiments.lockstep`).
    """
    path = Path(run_dir) / "config.json"
    if not path.is_file():
        return
    saved = read_json(path).get("physics")
    if saved != recorded_physics(physics):
        was = saved or "the single simulator (or a stack)"
        now = recorded_physics(physics) or "the single simulator (or a stack)"
        raise ValueError(
            f"{run_dir}: its run was learned on {was}; it cannot be resumed on {now} "
            "(give the same --lockstep-physics, or another directory)"
        )
