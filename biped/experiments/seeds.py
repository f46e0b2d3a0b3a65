"""Many seeds of one config, in parallel over processes, with the same results for any count.

Each seed is a whole, independent run seeded from itself (``numpy.random.default_rng(seed)``)
in its own directory ``seed-NNN``, so the number of worker processes changes only how long it
takes, never what comes out.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from biped.experiments.run import run_learning
from biped.tasks.twrl_config import TWRLConfig


def seed_dir(root: str | os.PathLike[str], seed: int) -> Path:
    """The run directory of ``seed`` under ``root``."""
    return Path(root) / f"seed-{seed:03d}"


def _run_one(job: tuple[dict, int, str | None]) -> dict:
    config, seed, out = job
    return run_learning(TWRLConfig.from_dict(config), seed, out)


def run_seeds(
    config: TWRLConfig,
    seeds: Sequence[int],
    root: str | os.PathLike[str] | None = None,
    max_workers: int | None = None,
) -> list[dict]:
    """Run ``config`` once per seed; return the summaries in the order of ``seeds``.

    Parameters
    ----------
    config : TWRLConfig
        What every run learns.
    seeds : sequence of int
        One run each.
    root : path, optional
        Runs go to ``root/seed-NNN`` (resumed if a checkpoint is there); nothing written if None.
    max_workers : int, optional
        Worker processes; ``os.cpu_count()`` by default; 1 runs in this process.
    """
    workers = max_workers if max_workers is not None else os.cpu_count() or 1
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"max_workers must be a positive integer, got {max_workers!r}")
    jobs = [
        (config.to_dict(), int(s), None if root is None else str(seed_dir(root, s))) for s in seeds
    ]
    if workers == 1 or len(jobs) <= 1:
        return [_run_one(job) for job in jobs]
    with ProcessPoolExecutor(max_workers=min(workers, len(jobs))) as pool:
        return list(pool.map(_run_one, jobs))
