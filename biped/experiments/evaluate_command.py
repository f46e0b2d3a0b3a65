"""What ``biped evaluate`` runs: a run's frozen agent, or a baseline, on held-out episodes.

A run directory is evaluated under its own config (``config.json``) with the agent of its
``checkpoint.npz``, frozen (:class:`~biped.tasks.frozen.FrozenPolicy`); a baseline
(:data:`~biped.tasks.evaluate.BASELINES`) under a config built from the defaults of
:class:`~biped.tasks.twrl_config.TWRLConfig`. Either way ``changes`` (the command's options)
override the config through :meth:`TWRLConfig.replace`, so any setting a config holds can be
changed for the evaluation without touching how episodes are drawn.
"""

from __future__ import annotations

import os
import time
from collections.abc import Mapping
from pathlib import Path

from biped.experiments.checkpoint import load_checkpoint
from biped.experiments.replay import run_config
from biped.robots.registry import merge_params
from biped.tasks.evaluate import evaluate
from biped.tasks.twrl_config import is_3d, task_defaults

#: Episodes a process of ``biped evaluate`` walks in lockstep by default (engine "ours").
DEFAULT_BATCH = 32


def run_agent(run_dir: str | os.PathLike[str]):
    """The config, seed and final learner of the run in ``run_dir`` (a 3D robot's: its list of
    learners, one per agent)."""
    config, seed = run_config(run_dir)
    checkpoint = Path(run_dir) / "checkpoint.npz"
    if not checkpoint.exists():
        raise ValueError(f"{run_dir} has no checkpoint.npz: the run has no agent yet")
    progress = load_checkpoint(checkpoint).progress
    return config, seed, progress.learners if is_3d(config.robot) else progress.learner


def evaluate_target(
    run_dir: str | os.PathLike[str] | None = None,
    policy: str | None = None,
    robot: str | None = None,
    changes: Mapping[str, object] | None = None,
    episodes: int = 20,
    seed: int = 0,
    workers: int = 1,
    batch: int | None = None,
) -> dict:
    """Evaluate a run's frozen agent (``run_dir``) or a baseline (``policy`` on ``robot``).

    ``batch`` episodes a process walks in lockstep (:func:`~biped.tasks.evaluate.evaluate`);
    None: :data:`DEFAULT_BATCH` on engine ``"ours"``, one at a time on another.

    Returns
    -------
    dict
        :func:`~biped.tasks.evaluate.evaluate`'s result without the per-episode rows, plus
        ``policy``, ``run_dir`` (or None), ``failure_per_episode``, ``config``, ``batch`` and
        ``wall_s``.
    """
    if (run_dir is None) == (policy is None):
        raise ValueError("give a run directory, or --policy POLICY with a ROBOT; not both")
    changes = dict(changes or {})
    if run_dir is not None:
        config, _, agent = run_agent(run_dir)
        source = agent
        name = "frozen greedy agent"
    else:
        if robot is None:
            raise ValueError("--policy needs a ROBOT to walk")
        config = task_defaults(robot)
        source = name = policy
    if run_dir is not None:
        for key in (
            "action_base",
            "correction_range_m",
            "lateral_action_base",
            "lateral_correction_range_m",
        ):
            if key in changes and changes[key] != getattr(config, key):
                raise ValueError(
                    f"{run_dir}: an agent's actions are its run's ({key} "
                    f"{getattr(config, key)!r}); --action-base, --correction-range and their "
                    "lateral ones go with --policy"
                )
    params = changes.pop("robot_params", ())
    # The options' parameters override the run's by name (a run's robot, varied).
    config = config.replace(robot_params=merge_params(config.robot_params, params), **changes)
    started = time.perf_counter()
    if batch is None:
        # The batched controller knows nothing of the terrain: a knowing tick walks alone.
        blind = config.controller_terrain_knowledge == "none"
        batch = DEFAULT_BATCH if config.engine == "ours" and blind else 1
    result = evaluate(config, source, episodes=episodes, seed=seed, workers=workers, batch=batch)
    rows = result.pop("rows")
    result.update(
        policy=name,
        run_dir=None if run_dir is None else str(run_dir),
        failure_per_episode=[r["failure"] for r in rows],
        config=config.to_dict(),
        batch=batch,
        wall_s=round(time.perf_counter() - started, 3),
    )
    return result
