"""What ``biped learn`` runs; the learned controller that ``biped walk`` replays.

:func:`run_learn_command` learns foot placement for one robot and one seed and reports the
learning curve; :func:`learned_controller` turns a saved agent (a run's ``checkpoint.npz``) back
into a Turkey Walking controller that places its feet greedily by the learned Q.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence

from biped.control.turkey import TurkeyWalking
from biped.control.turkey3d import TurkeyWalking3D
from biped.experiments.checkpoint import Checkpoint, load_checkpoint
from biped.experiments.run import run_learning
from biped.robots.robot import Robot
from biped.tasks.twrl import (
    action_set,
    controller_parameters,
    knows_riser,
    knows_slope,
    learned_placement,
    plane_policy,
    with_speed,
)
from biped.tasks.twrl_config import task_defaults
from biped.validation import check_seed


def run_learn_command(
    robot_name: str,
    robot_params: Sequence[str] = (),
    approximator: str = "cmac",
    learn: str = "end-position",
    ankle_control: bool = True,
    random_start: bool = False,
    seed: int = 0,
    max_trials: int | None = None,
    out_dir: str | os.PathLike[str] | None = None,
    learn_planes: str | None = None,
) -> dict:
    """Learn foot placement from zero knowledge; return the report of ``biped learn``.

    The task is :func:`~biped.tasks.twrl_config.task_defaults` of the robot with these changes
    (``learn_planes`` for a 3D robot only; None keeps its default).

    Returns
    -------
    dict
        ``success``, ``trials_to_success`` (None on failure), ``trials``, ``walk_s_per_trial``
        (the learning curve), ``sim_s``, ``wall_s``, ``seed``, ``out_dir`` and ``config``.
    """
    changes = {} if max_trials is None else {"max_trials": max_trials}
    if learn_planes is not None:
        changes["learn_planes"] = learn_planes
    config = task_defaults(robot_name).replace(
        robot_params=tuple(robot_params),
        approximator=approximator,
        learn=learn,
        ankle_control=ankle_control,
        random_start=random_start,
        **changes,
    )
    check_seed(seed)
    summary = run_learning(config, seed, out_dir)
    keys = ("success", "trials_to_success", "trials", "walk_s_per_trial", "sim_s", "wall_s")
    report = {key: summary[key] for key in keys}
    report.update(seed=seed, out_dir=None if out_dir is None else str(out_dir))
    report["config"] = summary["config"]
    return report


def learned_controller(
    robot: Robot,
    agent: str | os.PathLike[str] | Checkpoint,
    speed_mps: float,
    known_slope_rad: Callable[[float], float] | None = None,
    known_riser: Callable[[float], tuple[float, float]] | None = None,
) -> TurkeyWalking | TurkeyWalking3D:
    """Turkey Walking whose feet go where the saved agent says, greedily, without learning.

    Parameters
    ----------
    robot : Robot
        The robot to walk (normally the one the agent learned on).
    agent : path or Checkpoint
        A run's ``checkpoint.npz`` (what ``biped learn --out DIR`` writes), or one loaded.
    speed_mps : float
        The ankle control's desired speed v_d (m/s); the agent learned at its config's.
    known_slope_rad : callable, optional
        What the agent is told of the ground walked on at x (rad), for an agent of the terrain
        knowledge "local-slope" or "next-step" (required for one:
        :func:`~biped.tasks.twrl.known_ground_rad` of that ground; ignored by the others, which
        know nothing of it).
    known_riser : callable, optional
        The next riser of the ground walked on, for an agent of the terrain knowledge
        "next-riser" (required for one: :func:`~biped.tasks.twrl.known_riser` of that ground).
    """
    saved = agent if isinstance(agent, Checkpoint) else load_checkpoint(agent)
    params = with_speed(controller_parameters(saved.config, robot), speed_mps)
    slope = knows_slope(saved.config)
    if slope and known_slope_rad is None:
        raise ValueError(
            f"the agent learned with terrain_knowledge {saved.config.terrain_knowledge!r}: give "
            "what it knows of the ground (known_ground_rad)"
        )
    riser = knows_riser(saved.config)
    if riser and known_riser is None:
        raise ValueError(
            "the agent learned with terrain_knowledge 'next-riser': give what it knows of the "
            "ground (known_riser)"
        )
    if not robot.planar:
        # A 3D robot's agents, frozen, each in its plane (biped.tasks.planes).
        placement = plane_policy(saved.config, saved.progress.learners)
        known = known_slope_rad if slope else None
        return TurkeyWalking3D(robot, params, placement, known_ground_rad=known)
    placement = learned_placement(saved.progress.learner, action_set(saved.config), slope, riser)
    return TurkeyWalking(
        robot,
        params,
        placement,
        known_slope_rad=known_slope_rad if slope else None,
        known_riser=known_riser if riser else None,
    )
