"""A placement policy judged on held-out episodes: how often it walks the success time.

:func:`evaluate` walks a policy (a learned agent, frozen, or a baseline) on ``episodes``
episodes of a :class:`~biped.tasks.twrl_config.TWRLConfig`. Each episode is one
:meth:`~biped.tasks.twrl.WalkingTask.run_episode`, the very walk a learning trial is (the same
start drawing, controller and failure checks), that ends at a failure or after the config's
``success_walk_s``; it walks without learning.

The held-out streams, stated. A learning run of seed ``s`` draws everything from
``numpy.random.default_rng(s)``, whose ``SeedSequence(s)`` has an empty spawn key. Episode
``e`` of an evaluation of seed ``S`` draws everything (its start, and whatever else a config
makes random) from its own ``SeedSequence(S, spawn_key=(EVALUATION_STREAM, e))``. NumPy pads
the entropy of a sequence with a spawn key to its full pool (four 32-bit words) before
appending the key, so for every seed below 2**128 the two kinds of sequence hash different
words: learning and evaluation streams are disjoint, whatever the seeds, and the evaluation of
seed ``S`` is the same set of episodes for every run and every baseline it is compared with.

One generator per episode also makes the result independent of the number of worker
processes. When an episode draws nothing from its generator (a fixed start on fixed ground,
with policies that hold no generator), every episode is that same walk: it is walked once and
counted ``episodes`` times, and the result says so (``distinct_episodes`` is 1).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace

import numpy as np

from biped.control.placement import FixedPlacement, FootPlacementPolicy
from biped.control.presets import placement_policy, placement_policy_3d
from biped.learning import QLearner
from biped.tasks.actions import ConstantAction
from biped.tasks.batch_walk import EpisodeJob, batch_physics_available, run_batched
from biped.tasks.frontal import OutwardLateral
from biped.tasks.observation import FAILURE_KINDS
from biped.tasks.planes import FollowingPlanePlacement, PlanePlacement, lateral_rule, sagittal_rule
from biped.tasks.twrl import Episode, WalkingTask, action_set
from biped.tasks.twrl_config import TWRLConfig, is_3d

#: The first word of every evaluation episode's spawn key (see the module).
EVALUATION_STREAM = 0xE7A1

#: The baselines by name; ``constant:END_M`` holds the end position END_M (m) every step and
#: ``action:I`` holds action I of the config's action set.
BASELINES = ("raibert", "capture-point", "constant:END_M", "action:I")
#: A 3D robot's baselines: the 3D presets (:func:`~biped.control.presets.placement_policy_3d`);
#: ``constant:END_M`` holds the sagittal end position (the lateral by the reference M2 rule),
#: ``lateral:OUT_M`` the lateral one OUT_M outward of the body origin (the sagittal by
#: Raibert's rule), ``constant:END_M:OUT_M`` both.
BASELINES_3D = (
    "raibert",
    "capture-point",
    "m2-reference",
    "constant:END_M[:OUT_M]",
    "lateral:OUT_M",
)


def _metres(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and -1.0 <= value <= 1.0):
        raise ValueError(f"policy {what} needs a number in [-1, 1] m, got {text!r}")
    return value


def baseline_policy_3d(name: str, config: TWRLConfig) -> FootPlacementPolicy:
    """The 3D baseline ``name`` (one of :data:`BASELINES_3D`) with the config's swing time."""
    if name in ("raibert", "capture-point", "m2-reference"):
        return placement_policy_3d(name)
    kind, _, value = name.partition(":")
    if kind == "lateral":
        outward = OutwardLateral(_metres(value, "lateral:OUT_M"))
        return FollowingPlanePlacement(sagittal_rule(), lateral_rule=outward)
    if kind == "constant":
        end, _, out = value.partition(":")
        sagittal = FixedPlacement(_metres(end, "constant:END_M"), config.fixed_swing_time_s)
        if out:
            return PlanePlacement(sagittal, lateral_rule=OutwardLateral(_metres(out, "OUT_M")))
        return FollowingPlanePlacement(sagittal, lateral_rule=lateral_rule())
    raise ValueError(
        f"policy must be one of {', '.join(BASELINES_3D)} for a 3D robot; got {name!r}"
    )


def episode_generator(seed: int, episode: int) -> np.random.Generator:
    """The generator of evaluation episode ``episode`` of seed ``seed`` (see the module)."""
    for name, value in (("seed", seed), ("episode", episode)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
            raise ValueError(f"{name} must be a non-negative integer, got {value!r}")
    sequence = np.random.SeedSequence(int(seed), spawn_key=(EVALUATION_STREAM, int(episode)))
    return np.random.default_rng(sequence)


def baseline_policy(name: str, config: TWRLConfig) -> FootPlacementPolicy:
    """The baseline ``name`` (one of :data:`BASELINES`) for the task of ``config``.

    Raibert's rule and the capture point are the presets of ``biped walk`` with the config's
    swing time; a constant end position keeps the config's swing time too. A 3D robot's are
    :func:`baseline_policy_3d`'s.
    """
    if is_3d(config.robot):
        return baseline_policy_3d(name, config)
    if name in ("raibert", "capture-point"):
        return replace(placement_policy(name), swing_time_s=config.fixed_swing_time_s)
    kind, _, value = name.partition(":")
    if kind == "constant":
        try:
            end_m = float(value)
        except ValueError:
            end_m = math.nan
        if not (math.isfinite(end_m) and -1.0 <= end_m <= 1.0):
            raise ValueError(
                f"policy constant:END_M needs END_M in [-1, 1] m ahead of the hip, got {value!r}"
            )
        return FixedPlacement(end_m, config.fixed_swing_time_s)
    if kind == "action":
        actions = action_set(config)
        if not (value.isdigit() and int(value) < actions.n_actions):
            raise ValueError(
                f"policy action:I needs I in 0..{actions.n_actions - 1}, got {value!r}"
            )
        if actions.residual:
            return ConstantAction(actions, int(value))
        swing = actions.swing(int(value))
        return FixedPlacement(swing.end_ahead_of_hip_m, swing.swing_time_s)
    raise ValueError(f"policy must be one of {', '.join(BASELINES)}; got {name!r}")


def _policy(source: str | dict | list, task: WalkingTask) -> FootPlacementPolicy:
    """A baseline by name, or the frozen policy of a learner's :meth:`QLearner.state_dict`
    (of a 3D robot's learners' state dicts, a list)."""
    return policy_maker(source, task)()


def policy_maker(
    source: str | dict | list, task: WalkingTask
) -> Callable[[], FootPlacementPolicy]:
    """What makes :func:`_policy`'s policy, each call a new one; the learners are read once
    and shared (a frozen policy does not change them)."""
    if isinstance(source, str):
        return lambda: baseline_policy(source, task.config)
    if isinstance(source, list):
        learners = [QLearner.from_state_dict(d) for d in source]
    else:
        learners = [QLearner.from_state_dict(source)]
    return lambda: task.frozen_policy(learners)


def _episode_row(index: int, episode: Episode) -> dict:
    failure = episode.failure
    frontal = {}
    if episode.lateral_drift_m is not None:
        frontal = {"lateral_drift_m": episode.lateral_drift_m, "roll_rms_rad": episode.roll_rms_rad}
    errors = episode.speed_errors_mps
    if errors is not None:
        # Summed (not averaged) so that the summary's mean over every step is exact.
        frontal["speed_error_sum_mps"] = math.fsum(errors)
        frontal["speed_error_steps"] = len(errors)
    return {
        **frontal,
        "episode": index,
        "walk_s": episode.walk_s,
        "failure": failure.kind if failure else "",
        "reason": failure.reason if failure else "",
        "steps": episode.steps,
        "distance_m": episode.distance_m,
        "posture": episode.start.posture,
        "start_speed_mps": episode.start.speed_mps,
    }


def _generator_state(rng: np.random.Generator) -> str:
    return repr(rng.bit_generator.state)


def _run_episodes(
    job: tuple[dict, str | dict, int, Sequence[int], int],
) -> list[tuple[dict, bool]]:
    """Walk episodes ``indices`` of ``seed`` (in lockstep, ``batch`` at a time, when ``batch``
    is above 1); each row with whether it drew from its generator."""
    config, source, seed, indices, batch = job
    task = WalkingTask(TWRLConfig.from_dict(config))
    if batch > 1:
        return _run_batched(task, source, seed, indices, batch)
    policy = _policy(source, task)
    rows = []
    for index in indices:
        rng = episode_generator(seed, index)
        before = _generator_state(rng)
        episode = task.run_episode(policy, rng)
        rows.append((_episode_row(index, episode), _generator_state(rng) != before))
    return rows


def batch_physics(config: TWRLConfig) -> str:
    """The physics of a batched evaluation of ``config``
    (:data:`~biped.tasks.batch_walk.PHYSICS`): the batch simulator, pushes included (scheduled
    on its slots); a stack of single simulators only where it is not installed."""
    return "batch" if batch_physics_available() else "stack"


def _run_batched(
    task: WalkingTask, source: str | dict | list, seed: int, indices: Sequence[int], batch: int
) -> list[tuple[dict, bool]]:
    """:func:`_run_episodes` in lockstep (:mod:`biped.tasks.batch_walk`): a policy and a
    generator per episode, the episodes ``batch`` at a time."""
    make_policy = policy_maker(source, task)
    jobs, before = [], {}
    for index in indices:
        rng = episode_generator(seed, index)
        before[index] = _generator_state(rng)
        jobs.append(EpisodeJob(index, make_policy(), rng))
    episodes = run_batched(task, jobs, batch, batch_physics(task.config))
    return [
        (_episode_row(job.key, episodes[job.key]), _generator_state(job.rng) != before[job.key])
        for job in jobs
    ]


def evaluate(
    config: TWRLConfig,
    policy: str | QLearner | list[QLearner],
    episodes: int = 20,
    seed: int = 0,
    workers: int = 1,
    batch: int = 1,
) -> dict:
    """Walk ``policy`` on ``episodes`` held-out episodes of ``config``; return the result.

    Parameters
    ----------
    config : TWRLConfig
        The task: robot, controller, starts, failure checks, ``success_walk_s``.
    policy : str or QLearner or list of QLearner
        A baseline's name (:data:`BASELINES`, :data:`BASELINES_3D`) or a learner, evaluated
        frozen (:class:`~biped.tasks.frozen.FrozenPolicy`); a 3D robot's run's learners, a list
        (:meth:`~biped.tasks.twrl.WalkingTask.plane_policy`).
    episodes : int
        How many episodes.
    seed : int
        The evaluation seed (see the module for its streams).
    workers : int
        Processes; the result is the same for any number.
    batch : int
        Episodes walked in lockstep by each process (:mod:`biped.tasks.batch_walk`, on the
        batch simulator; engine ``"ours"`` only); 1 walks them one at a time. Each episode's
        success, walk time and steps are the same for any number (to the batch simulator's
        round-off, see :mod:`biped.tasks.batch_walk`).

    Returns
    -------
    dict
        ``success_rate`` (the fraction of episodes that walk ``success_walk_s``),
        ``walk_s_per_episode``, ``mean_walk_s``, ``mean_speed_mps`` (distance over time, all
        episodes together), ``failures`` (counts by kind), ``diverged_episodes`` (those whose
        simulation diverged, counted as falls), ``distinct_episodes``, ``episodes``,
        ``seed``, ``success_walk_s``, ``mean_speed_error_mps`` and ``speed_error_steps``
        (with speed commands, ``TWRLConfig.speed_command_mps``: the mean over every touchdown
        of every episode of ``|v_step - v_d|``, the step's mean hip speed against the command
        in force at the touchdown, the quantity the ``"speed"`` reward weighs
        (:attr:`~biped.tasks.twrl.Episode.speed_errors_mps`), and how many touchdowns; None
        and 0 without speed commands) and ``rows`` (one dict per episode).
    """
    for name, value, low in (
        ("episodes", episodes, 1),
        ("workers", workers, 1),
        ("batch", batch, 1),
    ):
        if isinstance(value, bool) or not isinstance(value, int) or value < low:
            raise ValueError(f"{name} must be a positive integer, got {value!r}")
    if batch > 1 and config.engine != "ours":
        raise ValueError(f"batch needs engine 'ours', got TWRLConfig.engine = {config.engine!r}")
    episode_generator(seed, 0)  # validates the seed
    if isinstance(policy, (list, tuple)):
        source = [learner.state_dict() for learner in policy]
    else:
        source = policy.state_dict() if isinstance(policy, QLearner) else str(policy)
    if isinstance(source, str):
        baseline_policy(source, config)  # a bad name fails here, not in a worker
    data = config.to_dict()
    if batch > 1 and _conditions_draw(config, seed):
        # Every episode differs: episode 0 walks in the batch with the rest.
        first, rest = None, list(range(episodes))
    else:
        first, drew = _run_episodes((data, source, seed, [0], 1))[0]
        if not drew:
            rows = [{**first, "episode": i} for i in range(episodes)]
            return _summary(config, seed, rows, distinct=1)
        rest = list(range(1, episodes))
    chunks = [rest[k::workers] for k in range(workers) if rest[k::workers]]
    jobs = [(data, source, seed, chunk, batch) for chunk in chunks]
    if workers == 1 or len(jobs) <= 1:
        done = [_run_episodes(job) for job in jobs]
    else:
        with ProcessPoolExecutor(max_workers=len(jobs)) as pool:
            done = list(pool.map(_run_episodes, jobs))
    walked = [row for chunk in done for row, _ in chunk]
    rows = sorted(walked if first is None else [first, *walked], key=lambda r: r["episode"])
    return _summary(config, seed, rows, distinct=episodes)


def _conditions_draw(config: TWRLConfig, seed: int) -> bool:
    """Whether drawing episode 0's conditions (start, terrain, ...) takes from its generator."""
    rng = episode_generator(seed, 0)
    before = _generator_state(rng)
    WalkingTask(config).conditions(rng)
    return _generator_state(rng) != before


def _summary(config: TWRLConfig, seed: int, rows: list[dict], distinct: int) -> dict:
    walk_s = [r["walk_s"] for r in rows]
    successes = sum(1 for r in rows if r["failure"] == "")
    total_s = sum(walk_s)
    frontal = {}
    if rows and "lateral_drift_m" in rows[0]:
        # A 3D robot's: means over the episodes.
        frontal = {
            "mean_lateral_drift_m": sum(r["lateral_drift_m"] for r in rows) / len(rows),
            "mean_roll_rms_rad": sum(r["roll_rms_rad"] for r in rows) / len(rows),
        }
    error_steps = sum(r.get("speed_error_steps", 0) for r in rows)
    speed_error = None
    if rows and "speed_error_steps" in rows[0] and error_steps:
        speed_error = math.fsum(r["speed_error_sum_mps"] for r in rows) / error_steps
    return {
        **frontal,
        "episodes": len(rows),
        "seed": seed,
        "success_walk_s": config.success_walk_s,
        "success_rate": successes / len(rows),
        "successes": successes,
        "walk_s_per_episode": walk_s,
        "mean_walk_s": total_s / len(rows),
        "mean_speed_mps": sum(r["distance_m"] for r in rows) / total_s if total_s > 0 else 0.0,
        "mean_speed_error_mps": speed_error,
        "speed_error_steps": error_steps,
        "failures": {kind: sum(1 for r in rows if r["failure"] == kind) for kind in FAILURE_KINDS},
        "diverged_episodes": [
            r["episode"] for r in rows if r["reason"].startswith("simulation diverged")
        ],
        "distinct_episodes": distinct,
        "rows": rows,
    }
