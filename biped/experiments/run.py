"""One learning run on disk: a config and a seed, in a run directory that it can resume from.

The run directory holds:

- ``config.json``: the full resolved :class:`~biped.tasks.twrl_config.TWRLConfig` and the seed;
- ``trials.csv``: one row per trial (trial, walk_s, steps, failure, reason, sim_s, posture,
  start_speed_mps, distance_m);
- ``checkpoint.npz``: the agent, the generator's state and the records, after every trial
  (:mod:`biped.experiments.checkpoint`); it is also the agent that ``biped walk --controller
  learned --agent PATH`` replays;
- ``summary.json``: the outcome, written when the run ends.

A config of ``init_agent`` starts from that agent (:mod:`biped.experiments.init_agent`), read
when the run starts; a resumed run continues from its own checkpoint and does not read it again.

Every file is written atomically. Started again on a directory with a checkpoint, the run
continues from it, and ends exactly as it would have without the interruption. A run writes
only into a new or empty directory or one of its own config and seed, and holds the directory's
lock while it runs (:mod:`biped.experiments.run_dir`).
"""

from __future__ import annotations

import dataclasses
import math
import os
import time
from collections.abc import Callable
from pathlib import Path

from biped.experiments.checkpoint import load_checkpoint, save_checkpoint
from biped.experiments.files import write_csv, write_json
from biped.experiments.init_agent import start_progress
from biped.experiments.run_dir import check_physics, claim_run_dir
from biped.experiments.state_use import (
    desired_speeds,
    partial_placement_slope,
    placement_slope,
)
from biped.tasks.twrl import (
    Progress,
    TrialRecord,
    WalkingTask,
    action_set,
    agent_names,
    learn,
)
from biped.tasks.twrl_config import TWRLConfig

RECORD_COLUMNS = tuple(f.name for f in dataclasses.fields(TrialRecord))


class Interrupted(Exception):
    """Raised by the trial hook to stop a run early (``stop_after_trials``: tests of
    resuming)."""


def state_use(progress: Progress, config: TWRLConfig) -> dict:
    """Does the final agent use its state? Over the touchdown states the run visited: the
    highest value (no return exceeds 0) and the slope of the greedy end position against the
    hip speed (:func:`~biped.experiments.state_use.placement_slope`; NaN as None); with speed
    commands also its partial slope at a fixed command
    (:func:`~biped.experiments.state_use.partial_placement_slope`); with a residual action set
    the correction's own slopes too (pooled, and with commands partial)."""
    visited = progress.visited_states()
    learner = progress.learner
    q_max = max((float(learner.values(s).max()) for s in visited), default=None)
    if agent_names(config)[0] != "sagittal":
        # A 3D robot's frontal or joint agent: no end position against the hip speed to fit.
        return {"touchdowns": len(visited), "q_max_visited": q_max, "greedy_slope_s": None}
    actions = action_set(config)
    desired = desired_speeds(config, visited)
    fit = placement_slope(learner.values, actions, visited, desired)
    out = {
        "touchdowns": len(visited),
        "q_max_visited": q_max,
        "greedy_slope_s": None if math.isnan(fit.slope_s) else fit.slope_s,
    }
    if config.speed_command_mps:
        # The command is in the state and the speed follows it: the pooled slope mixes them.
        partial = partial_placement_slope(learner.values, actions, visited).slope_s
        out["greedy_partial_slope_s"] = None if math.isnan(partial) else partial
    if actions.residual:
        # The slope of the correction alone (with "raibert-capped", of the cap): the end
        # position's slope above includes the base's (Raibert's T_st / 2 + k = 0.4 s, less
        # where the reach clips it).
        part = placement_slope(learner.values, actions, visited, correction_only=True)
        out["greedy_correction_slope_s"] = None if math.isnan(part.slope_s) else part.slope_s
        if config.speed_command_mps:
            # And the correction's own partial slope at a fixed command.
            own = partial_placement_slope(
                learner.values, actions, visited, correction_only=True
            ).slope_s
            out["greedy_correction_partial_slope_s"] = None if math.isnan(own) else own
    return out


def summarise(progress: Progress, config: TWRLConfig, seed: int, wall_s: float) -> dict:
    """The outcome of a run, JSON-ready."""
    success = progress.learned(config)
    return {
        "seed": seed,
        "success": success,
        "trials": progress.trials,
        "trials_to_success": progress.trials if success else None,
        "walk_s_per_trial": [r.walk_s for r in progress.records],
        "failures": [r.failure for r in progress.records],
        "diverged_trials": [
            i + 1
            for i, r in enumerate(progress.records)
            if r.reason.startswith("simulation diverged")
        ],
        "sim_s": progress.sim_s,
        "wall_s": wall_s,
        "q_updates": progress.learner.n_updates,
        **state_use(progress, config),
        **_validation(progress, config),
        "config": config.to_dict(),
    }


def _validation(progress: Progress, config: TWRLConfig) -> dict:
    """With ``validation_courses``: the validation after the last trial (None if there was
    none), as ``{"validation": ...}``; nothing otherwise, so that a run without it is recorded
    as before."""
    if config.validation_courses == 0:
        return {}
    last = progress.validation
    if last is None or last[0] != progress.trials:
        return {"validation": None}
    v = last[1]
    return {
        "validation": {
            "passed": v.passed,
            "successes": v.successes,
            "walked": v.walked,
            "needed": v.needed,
            "walk_s": v.walk_s,
        }
    }


def write_trials(path: Path, progress: Progress) -> None:
    """``trials.csv``: one row per trial of ``progress``."""
    rows = [[getattr(r, name) for name in RECORD_COLUMNS] for r in progress.records]
    write_csv(path, RECORD_COLUMNS, rows)


def resume_progress(
    out: Path, config: TWRLConfig, seed: int, physics: str | None = None
) -> tuple[Progress, float]:
    """The progress of the run in ``out`` and its wall time so far, from its checkpoint (a
    new run's start if there is none), to go on on ``physics`` (None: the single simulator).

    Raises
    ------
    ValueError
        If the checkpoint is of another config or seed, or its run was learned on other
        physics (:func:`~biped.experiments.run_dir.check_physics`).
    """
    check_physics(out, physics)
    checkpoint = out / "checkpoint.npz"
    if not checkpoint.exists():
        return start_progress(config, seed), 0.0
    saved = load_checkpoint(checkpoint)
    if saved.config != config or saved.seed != seed:
        raise ValueError(
            f"{out}: its checkpoint is of another config or seed (seed {saved.seed}); "
            "use another directory"
        )
    return saved.progress, saved.wall_s


def run_learning(
    config: TWRLConfig,
    seed: int,
    out_dir: str | os.PathLike[str] | None = None,
    stop_after_trials: int | None = None,
    on_trial: Callable[[Progress], None] | None = None,
) -> dict:
    """Learn with ``config`` from ``numpy.random.default_rng(seed)``; return the summary.

    Parameters
    ----------
    config : TWRLConfig
        The run.
    seed : int
        Seeds the run's only generator.
    out_dir : path, optional
        The run directory (created); a checkpoint there is resumed. Nothing is written if None.
        A directory that is in use, or holds anything but a run of this config and seed, is
        refused with :class:`~biped.experiments.run_dir.RunDirRefused` before anything is
        written.
    stop_after_trials : int, optional
        Stop (as an interruption would) once the run has this many trials; the summary then
        has ``"interrupted": True`` and no ``summary.json`` is written.
    on_trial : callable, optional
        Called with the progress after each trial, once it is saved (a progress line).
    """
    if out_dir is None:
        return _run(config, seed, None, stop_after_trials, on_trial)
    with claim_run_dir(out_dir, config, seed) as out:
        return _run(config, seed, out, stop_after_trials, on_trial)


def _run(
    config: TWRLConfig,
    seed: int,
    out: Path | None,
    stop_after_trials: int | None,
    on_trial: Callable[[Progress], None] | None,
) -> dict:
    started = time.perf_counter()
    task = WalkingTask(config)
    if out is not None:
        progress, wall_before = resume_progress(out, config, seed)
        write_json(out / "config.json", {"seed": seed, "config": config.to_dict()})
    else:
        progress, wall_before = start_progress(config, seed), 0.0

    def after_trial(p: Progress) -> None:
        if out is not None:
            wall = wall_before + time.perf_counter() - started
            save_checkpoint(out / "checkpoint.npz", p, config, seed, wall)
            write_trials(out / "trials.csv", p)
        if on_trial is not None:
            on_trial(p)
        if stop_after_trials is not None and p.trials >= stop_after_trials:
            raise Interrupted

    interrupted = False
    try:
        if stop_after_trials is not None and progress.trials >= stop_after_trials:
            raise Interrupted
        learn(task, progress, after_trial)
    except Interrupted:
        interrupted = True
    summary = summarise(progress, config, seed, wall_before + time.perf_counter() - started)
    summary["interrupted"] = interrupted
    if out is not None and not interrupted:
        write_json(out / "summary.json", summary)
    return summary
