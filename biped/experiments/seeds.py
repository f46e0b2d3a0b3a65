"""Many seeds of one config, in parallel over processes, with the same results for any count.

Each seed is a whole, independent run seeded from itself (``numpy.random.default_rng(seed)``)
in its own directory ``seed-NNN``, so the number of worker processes changes only how long it
takes, never what comes out. So does ``lockstep`` on single simulators (the seeds in groups,
each group's trials walked together: :mod:`biped.experiments.lockstep`); on the batch simulator
each run is its seed's alone on the batch.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from biped.experiments.lockstep import LOCKSTEP_PHYSICS, run_learning_lockstep
from biped.experiments.run import run_learning
from biped.tasks.twrl_config import TWRLConfig
from biped.validation import check_whole_number

#: The most seeds one lockstep may walk at once (one slot each).
MAX_LOCKSTEP = 1024


def seed_dir(root: str | os.PathLike[str], seed: int) -> Path:
    """The run directory of ``seed`` under ``root``."""
    return Path(root) / f"seed-{seed:03d}"


def _run_group(job: tuple[dict, list[int], list[str] | None, str | None]) -> list[dict]:
    config, seeds, outs, physics = job
    if physics is None:
        return [run_learning(TWRLConfig.from_dict(config), seeds[0], outs and outs[0])]
    return run_learning_lockstep(TWRLConfig.from_dict(config), seeds, outs, physics)


def lockstep_groups(seeds: Sequence[int], lockstep: int) -> list[list[int]]:
    """``seeds`` in groups of ``lockstep`` (the last may be smaller), in order."""
    check_whole_number(lockstep, "lockstep", 1, MAX_LOCKSTEP)
    seeds = [int(s) for s in seeds]
    return [seeds[i : i + lockstep] for i in range(0, len(seeds), lockstep)]


def run_seeds(
    config: TWRLConfig,
    seeds: Sequence[int],
    root: str | os.PathLike[str] | None = None,
    max_workers: int | None = None,
    lockstep: int = 1,
    lockstep_physics: str = "stack",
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
    lockstep : int
        1 (the default): each seed alone; N > 1: the seeds in groups of N, each group's runs
        learning in lockstep slots on ``lockstep_physics``
        (:func:`~biped.experiments.lockstep.run_learning_lockstep`: on ``"stack"`` bit for bit
        the runs alone; on ``"batch"`` each run that of its seed alone on the batch).
    lockstep_physics : str
        ``"stack"`` or ``"batch"``.
    """
    workers = max_workers if max_workers is not None else os.cpu_count() or 1
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"max_workers must be a positive integer, got {max_workers!r}")
    if lockstep_physics not in LOCKSTEP_PHYSICS:
        raise ValueError(
            f"lockstep_physics must be one of {', '.join(LOCKSTEP_PHYSICS)}, got "
            f"{lockstep_physics!r}"
        )
    lockstep = check_whole_number(lockstep, "lockstep", 1, MAX_LOCKSTEP)
    physics = lockstep_physics if lockstep > 1 else None
    jobs = [
        (config.to_dict(), group, None if root is None else [str(seed_dir(root, s)) for s in group],
         physics)
        for group in lockstep_groups(seeds, lockstep)
    ]  # fmt: skip
    if workers == 1 or len(jobs) <= 1:
        return [summary for job in jobs for summary in _run_group(job)]
    with ProcessPoolExecutor(max_workers=min(workers, len(jobs))) as pool:
        return [summary for group in pool.map(_run_group, jobs) for summary in group]
