"""Learning that starts from an agent learned before (``biped learn ... --init-agent DIR``).

A run whose config names ``init_agent`` (a run directory or its ``checkpoint.npz``) starts from
that run's agents: their weights, copied into learners of this run's own Q-learning settings
(step size, discount, exploration, traces), with no update counted yet. Everything else of the
run is fresh: its generator is ``numpy.random.default_rng(seed)``, its records empty. So an
agent learned on flat ground can go on learning on slopes or stairs, and one seed reproduces the
run bit for bit as long as the initial agent is the same.

The initial agent must fit this run: the same robot, the same agents (a 3D robot's
``learn_planes``), and per agent the same approximator over the same state box (the state's
components: ``terrain_knowledge``, ``speed_command_mps``, ``frontal_roll_state``), of the same
resolution and the same action set, its actions of the same base (``action_base``,
``lateral_action_base``: the same grid may be ends or corrections of a rule). Anything else is
a ``ValueError`` that names what differs.

The initial agent is read when the run starts, once: :func:`start_progress` is what a fresh run
starts from, and a resumed run continues from its own checkpoint without reading it again.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from biped.experiments.checkpoint import Checkpoint, load_checkpoint
from biped.learning import QLearner
from biped.tasks.twrl import (
    Progress,
    action_set,
    agent_names,
    frontal_action_set,
    new_learners,
    new_progress,
)
from biped.tasks.twrl_config import TWRLConfig

#: What each array of an approximator's state is, in the words of the config.
_APPROXIMATOR_KEYS = {
    "kind": "approximator",
    "lower": "state box (state_lower, and the components of terrain_knowledge, "
    "speed_command_mps, frontal_roll_state)",
    "upper": "state box (state_upper, and the components of terrain_knowledge, "
    "speed_command_mps, frontal_roll_state)",
    "n_actions": "number of actions",
    "tile_width": "CMAC tile widths (cmac_tile_width, slope_tile_width_rad)",
    "n_tilings": "CMAC tilings (cmac_tilings)",
    "n_cells": "table cells (table_cells)",
    "n_centres": "GRBF centres (grbf_centres)",
}


def init_checkpoint_path(init_agent: str) -> Path:
    """The checkpoint of ``init_agent``: the file itself, or a run directory's checkpoint.

    Raises
    ------
    ValueError
        Naming ``init_agent``, if there is no such file or directory checkpoint.
    """
    path = Path(init_agent)
    if path.is_dir():
        path = path / "checkpoint.npz"
    if not path.is_file():
        raise ValueError(
            f"TWRLConfig.init_agent {init_agent!r}: no checkpoint there (give a run directory "
            "of `biped learn --out DIR` or its checkpoint.npz)"
        )
    return path


def initial_learners(config: TWRLConfig, saved: Checkpoint, source: str) -> list[QLearner]:
    """Learners of ``config`` (in the order of :func:`~biped.tasks.twrl.agent_names`) that start
    from the weights of ``saved``'s agents.

    Raises
    ------
    ValueError
        Naming ``source`` and what differs, if ``saved``'s agents do not fit ``config``.
    """
    where = f"TWRLConfig.init_agent {source!r}"
    theirs = saved.config
    if theirs.robot != config.robot:
        raise ValueError(f"{where} learned on robot {theirs.robot!r}, this run is {config.robot!r}")
    names, their_names = agent_names(config), agent_names(theirs)
    if names != their_names:
        raise ValueError(
            f"{where} has the agents {', '.join(their_names)} (learn_planes "
            f"{theirs.learn_planes!r}), this run {', '.join(names)} ({config.learn_planes!r})"
        )
    _check_actions(config, theirs, where)
    fresh = new_learners(config)
    learners = []
    for name, new, old in zip(names, fresh, saved.progress.learners, strict=True):
        _check_approximator(new.approximator.state_dict(), old.approximator.state_dict(),
                            f"{where}, agent {name}")  # fmt: skip
        learners.append(QLearner(old.approximator.copy(), new.config, reset=False))
    return learners


def _check_actions(config: TWRLConfig, theirs: TWRLConfig, where: str) -> None:
    names = agent_names(config)
    for field, planes in (("action_base", ("sagittal",)), ("lateral_action_base", ("frontal",))):
        a, b = getattr(theirs, field), getattr(config, field)
        if a != b and any(name in names for name in planes):
            # The same grid of values means other placements: ends, or corrections of a rule.
            raise ValueError(
                f"{where}: its actions are of TWRLConfig.{field} {a!r}, this run's of {b!r}"
            )
    mine, other = action_set(config), action_set(theirs)
    if mine != other:
        raise ValueError(
            f"{where}: its action set (end positions {other.end_positions_m} m, swing times "
            f"{other.swing_times_s} s) is not this run's ({mine.end_positions_m} m, "
            f"{mine.swing_times_s} s): learn, end_range_m, swing_time_range_s, fixed_end_m, "
            "fixed_swing_time_s must agree"
        )
    if "frontal" in agent_names(config) or "joint" in agent_names(config):
        lateral, their_lateral = frontal_action_set(config), frontal_action_set(theirs)
        if lateral.outward_m != their_lateral.outward_m:
            raise ValueError(
                f"{where}: its lateral end positions {their_lateral.outward_m} m are not this "
                f"run's {lateral.outward_m} m (lateral_range_m)"
            )


def _check_approximator(mine: dict, theirs: dict, where: str) -> None:
    first = [key for key in _APPROXIMATOR_KEYS if key in mine or key in theirs]
    for key in first + sorted((set(mine) | set(theirs)) - set(first)):
        if key in ("weights", "hash_table"):
            continue  # the weights are what is taken; the hashing table comes with them
        a, b = mine.get(key), theirs.get(key)
        same = a is not None and b is not None and np.shape(a) == np.shape(b)
        if not (same and np.array_equal(a, b)):
            what = _APPROXIMATOR_KEYS.get(key, key)
            shown = [None if v is None else np.asarray(v).tolist() for v in (b, a)]
            raise ValueError(f"{where}: its {what} is {shown[0]!r}, this run's {shown[1]!r}")


def start_progress(config: TWRLConfig, seed: int) -> Progress:
    """What a fresh run of ``config`` and ``seed`` starts from: zero knowledge
    (:func:`~biped.tasks.twrl.new_progress`), or with ``config.init_agent`` that agent."""
    progress = new_progress(config, seed)
    if not config.init_agent:
        return progress
    path = init_checkpoint_path(config.init_agent)
    learners = initial_learners(config, load_checkpoint(path), config.init_agent)
    progress.learner = learners[0]
    progress.frontal_learner = learners[1] if len(learners) > 1 else None
    return progress
