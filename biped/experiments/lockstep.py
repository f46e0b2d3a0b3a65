"""Several seeds' learning runs on disk at once, their trials walked in lockstep slots.

:func:`run_learning_lockstep` is :func:`~biped.experiments.run.run_learning` of several seeds
of one config: each seed's run directory, checkpoint after every trial, resume and summary are
the same, but their trials are walked together by :func:`~biped.tasks.batch_walk.
learn_lockstep`, one slot per seed, each seed's next trial started as its last ends.

The physics of the slots (:data:`LOCKSTEP_PHYSICS`):

- ``"stack"``: each robot on its own single simulator; every run is bit for bit the run that
  :func:`run_learning` makes alone (trials, Q tables, summary: wall times apart);
- ``"batch"``: one :class:`~biped.dynamics.batch_simulator.BatchSimulator`; every run is bit
  for bit the same seed learning alone in a batch of one, whatever the other seeds do, and
  differs from the single simulator's run by the batch's round-off (amplified over a run's
  contacts). Such a run records ``"physics": "batch"`` in its ``config.json`` and summary, and
  is only resumed on the batch (resuming it elsewhere would end neither run's way).

A run's ``wall_s`` is its share of the lockstep's wall time (the lockstep's time divided by its
runs), added to the time it had before a resume.
"""

from __future__ import annotations

import os
import time
from collections.abc import Sequence
from contextlib import ExitStack
from pathlib import Path

from biped.experiments.checkpoint import save_checkpoint
from biped.experiments.files import write_json
from biped.experiments.init_agent import start_progress
from biped.experiments.run import Interrupted, resume_progress, summarise, write_trials
from biped.experiments.run_dir import check_physics, claim_run_dir, recorded_physics
from biped.tasks.batch_walk import learn_lockstep
from biped.tasks.twrl import Progress, WalkingTask
from biped.tasks.twrl_config import TWRLConfig

#: The physics of lockstep slots (see the module).
LOCKSTEP_PHYSICS = ("stack", "batch")


def run_learning_lockstep(
    config: TWRLConfig,
    seeds: Sequence[int],
    out_dirs: Sequence[str | os.PathLike[str]] | None = None,
    physics: str = "stack",
    stop_after_trials: int | None = None,
) -> list[dict]:
    """Learn ``config`` once per seed, the runs' trials in lockstep; their summaries in the
    order of ``seeds``.

    Parameters
    ----------
    config : TWRLConfig
        What every run learns (engine ``"ours"``).
    seeds : sequence of int
        One run each, distinct.
    out_dirs : sequence of path, optional
        Each run's directory (as :func:`~biped.experiments.run.run_learning`'s ``out_dir``:
        claimed, resumed from its checkpoint); nothing is written if None.
    physics : str
        One of :data:`LOCKSTEP_PHYSICS`.
    stop_after_trials : int, optional
        Stop every run (as an interruption would) once one has this many trials; the
        summaries then have ``"interrupted": True`` and no ``summary.json`` is written.

    Raises
    ------
    ValueError
        If ``physics`` is unknown, ``seeds`` are not distinct, ``out_dirs`` are not one per
        seed, or a directory holds a run of other physics (:func:`check_physics`).
    """
    if physics not in LOCKSTEP_PHYSICS:
        raise ValueError(f"physics must be one of {', '.join(LOCKSTEP_PHYSICS)}, got {physics!r}")
    seeds = [int(s) for s in seeds]
    if not seeds or len(set(seeds)) != len(seeds):
        raise ValueError(f"seeds must be distinct and at least one, got {seeds}")
    if out_dirs is not None and len(out_dirs) != len(seeds):
        raise ValueError(f"out_dirs must be one per seed ({len(seeds)}), got {len(out_dirs)}")
    with ExitStack() as claims:
        outs: list[Path | None] = [None] * len(seeds)
        if out_dirs is not None:
            for d in out_dirs:
                check_physics(d, physics)
            outs = [
                claims.enter_context(claim_run_dir(d, config, s))
                for d, s in zip(out_dirs, seeds, strict=True)
            ]
        return _run(config, seeds, outs, physics, stop_after_trials)


def _run(
    config: TWRLConfig,
    seeds: list[int],
    outs: list[Path | None],
    physics: str,
    stop_after_trials: int | None,
) -> list[dict]:
    started = time.perf_counter()
    task = WalkingTask(config)
    progresses: list[Progress] = []
    walls_before: list[float] = []
    for seed, out in zip(seeds, outs, strict=True):
        if out is None:
            progress, wall_before = start_progress(config, seed), 0.0
        else:
            progress, wall_before = resume_progress(out, config, seed, physics)
            record = {"seed": seed, "config": config.to_dict()}
            if recorded_physics(physics) is not None:
                record["physics"] = recorded_physics(physics)
            write_json(out / "config.json", record)
        progresses.append(progress)
        walls_before.append(wall_before)

    def wall_s(index: int) -> float:
        return walls_before[index] + (time.perf_counter() - started) / len(seeds)

    def after_trial(index: int, progress: Progress) -> None:
        out = outs[index]
        if out is not None:
            save_checkpoint(out / "checkpoint.npz", progress, config, seeds[index], wall_s(index))
            write_trials(out / "trials.csv", progress)
        if stop_after_trials is not None and progress.trials >= stop_after_trials:
            raise Interrupted

    interrupted = stop_after_trials is not None and any(
        p.trials >= stop_after_trials for p in progresses
    )
    if not interrupted:
        try:
            learn_lockstep(task, progresses, physics=physics, on_trial=after_trial)
        except Interrupted:
            interrupted = True
    summaries = []
    for index, (seed, out, progress) in enumerate(zip(seeds, outs, progresses, strict=True)):
        summary = summarise(progress, config, seed, wall_s(index))
        if recorded_physics(physics) is not None:
            summary["physics"] = recorded_physics(physics)
        summary["interrupted"] = interrupted
        if out is not None and not interrupted:
            write_json(out / "summary.json", summary)
        summaries.append(summary)
    return summaries


__all__ = ["LOCKSTEP_PHYSICS", "run_learning_lockstep"]
