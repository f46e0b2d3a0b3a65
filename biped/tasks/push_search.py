"""The largest push a walking robot survives, per direction: larger pushes until it falls.

Each trial walks from the standard start for the same time, with one push on the trunk at the
same moment (:class:`~biped.tasks.conditions.Push`, 0.1 s long); the impulse starts at
:data:`START_NS` and grows by :data:`STEP_NS` until a walk falls. The largest impulse walked
through is the answer for that direction. One push time means one phase of the gait: a robot
pushed at another instant of its step may take more or less.

:func:`push_search` walks a preset controller (``biped walk --push-search``);
:func:`policy_push_search` walks a placement policy of a learning task (a frozen agent or a
baseline of :mod:`biped.tasks.evaluate`) in the task's own walk and failure checks, from the
config's fixed start with no other push: :func:`largest_lateral_push` is its ``left`` and
``right`` searches, the column of M2's held-out tables.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from biped.control.placement import FootPlacementPolicy, SwingParameters, TouchdownState
from biped.control.presets import make_controller, make_controller_3d
from biped.dynamics.mujoco_engine import ENGINES, make_simulator
from biped.learning import QLearner
from biped.robots.robot import Robot
from biped.tasks.conditions import MAX_PUSH_NS, Push
from biped.tasks.evaluate import policy_maker
from biped.tasks.twrl import WalkingTask
from biped.tasks.twrl_config import TWRLConfig
from biped.tasks.walking import walk

#: Unit impulse of each direction, (x, y): forward is +x, left is +y.
DIRECTIONS = {
    "forward": (1.0, 0.0),
    "backward": (-1.0, 0.0),
    "left": (0.0, 1.0),
    "right": (0.0, -1.0),
}
#: The first impulse tried (N s), and the growth from one trial to the next (N s).
START_NS = 5.0
STEP_NS = 1.0
#: When the push comes (s of the walk): the start's transient has passed by then.
PUSH_AT_S = 5.0
#: A policy's search (:func:`policy_push_search`): the first impulse and the growth (N s), and
#: each trial's walk (s), 5 s past the push: M2's sideways falls come within 2 s of it.
POLICY_START_NS = 1.0
POLICY_STEP_NS = 1.0
POLICY_DURATION_S = 10.0


def directions_of(robot: Robot, name: str, field: str = "direction") -> tuple[str, ...]:
    """The directions of ``name`` (one of :data:`DIRECTIONS`, or ``all``) for ``robot``.

    A planar robot is pushed forward and backward only. ``field`` names the input in errors.
    """
    planar = ("forward", "backward")
    allowed = planar if robot.planar else tuple(DIRECTIONS)
    if name == "all":
        return allowed
    if name not in allowed:
        raise ValueError(
            f"{field} must be one of {', '.join(allowed)} or all for {robot.name!r}, got {name!r}"
        )
    return (name,)


def push_search(
    robot: Robot,
    controller_name: str,
    speed_mps: float,
    direction: str,
    duration_s: float,
    push_at_s: float = PUSH_AT_S,
    start_ns: float = START_NS,
    step_ns: float = STEP_NS,
    on_trial: Callable[[dict], None] | None = None,
    engine: str = "ours",
) -> dict:
    """Push harder, ``step_ns`` at a time from ``start_ns``, until the walk falls.

    Parameters
    ----------
    robot : Robot
        The robot.
    controller_name : str
        A preset (:data:`~biped.control.presets.CONTROLLER_NAMES`, or the 3D names for a 3D
        robot).
    speed_mps : float
        Desired speed (m/s).
    direction : str
        One of :data:`DIRECTIONS` (``left``/``right`` for 3D robots only).
    duration_s : float
        Each trial's walk (s); surviving means walking all of it. Longer than ``push_at_s``.
    push_at_s, start_ns, step_ns : float
        When the push comes (s), the first impulse and the growth (N s).
    on_trial : callable, optional
        Called with each trial's dict as soon as it is walked (to print it).
    engine : str
        The physics of the trials: ``"ours"`` or ``"mujoco"``
        (:func:`~biped.dynamics.mujoco_engine.make_simulator`).

    Returns
    -------
    dict
        ``direction``, ``largest_survived_ns`` (None when the first push already fells it),
        ``fell_at_ns`` (None when no push up to :data:`~biped.tasks.conditions.MAX_PUSH_NS`
        fells it) and ``trials``: per impulse ``impulse_ns``, ``fell``, ``walked_s``,
        ``fall_reason``.
    """
    (direction,) = directions_of(robot, direction)
    _check_search(duration_s, push_at_s, start_ns, step_ns)
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {', '.join(ENGINES)}; got {engine!r}")
    make = make_controller if robot.planar else make_controller_3d
    # One simulator for all trials (walk resets it); None walks on a fresh one of ours.
    simulator = None if engine == "ours" else make_simulator(engine, robot)

    def walked(push: Push) -> tuple[bool, float, str]:
        controller = make(robot, controller_name, speed_mps)
        result = walk(robot, controller, duration_s, pushes=[push], simulator=simulator)
        return result.fell, result.walked_s, result.fall_reason

    return _search(walked, direction, push_at_s, start_ns, step_ns, on_trial)


def _check_search(duration_s: float, push_at_s: float, start_ns: float, step_ns: float) -> None:
    if not (math.isfinite(duration_s) and duration_s > push_at_s >= 0.0):
        raise ValueError(
            f"duration_s must be longer than the push's time {push_at_s} s, got {duration_s!r}"
        )
    if not (math.isfinite(start_ns) and 0.0 < start_ns <= MAX_PUSH_NS):
        raise ValueError(f"start_ns must be in (0, {MAX_PUSH_NS:g}] N s, got {start_ns!r}")
    if not (math.isfinite(step_ns) and step_ns > 0.0):
        raise ValueError(f"step_ns must be a positive impulse (N s), got {step_ns!r}")


def _search(
    walked: Callable[[Push], tuple[bool, float, str]],
    direction: str,
    push_at_s: float,
    start_ns: float,
    step_ns: float,
    on_trial: Callable[[dict], None] | None,
) -> dict:
    """The search itself: ``walked(push)`` is one trial's (fell, walked_s, fall_reason)."""
    ux, uy = DIRECTIONS[direction]
    trials: list[dict] = []
    largest = None
    fell_at = None
    n = 0
    while (impulse := start_ns + n * step_ns) <= MAX_PUSH_NS + 1e-9:
        fell, walked_s, reason = walked(Push(push_at_s, ux * impulse, uy * impulse))
        trial = {
            "impulse_ns": impulse,
            "fell": fell,
            "walked_s": round(walked_s, 3),
            "fall_reason": reason,
        }
        trials.append(trial)
        if on_trial is not None:
            on_trial({"direction": direction, **trial})
        if fell:
            fell_at = impulse
            break
        largest = impulse
        n += 1
    return {
        "direction": direction,
        "largest_survived_ns": largest,
        "fell_at_ns": fell_at,
        "trials": trials,
    }


def policy_push_search(
    config: TWRLConfig,
    policy: str | list[QLearner],
    direction: str,
    duration_s: float = POLICY_DURATION_S,
    push_at_s: float = PUSH_AT_S,
    start_ns: float = POLICY_START_NS,
    step_ns: float = POLICY_STEP_NS,
    on_trial: Callable[[dict], None] | None = None,
) -> dict:
    """:func:`push_search` for a placement policy of the learning task of ``config``.

    Each trial is :meth:`~biped.tasks.twrl.WalkingTask.run_episode` of ``config`` with a fixed
    start (``random_start`` off), ``success_walk_s = duration_s`` and no drawn pushes: the one
    push is the only one; surviving is walking ``duration_s`` without any of the task's
    failures. Nothing is random, so the search is the same on every call.

    Parameters
    ----------
    config : TWRLConfig
        The task (robot, controller, failure checks) whose walk is pushed.
    policy : str or list of QLearner
        A baseline's name (:func:`~biped.tasks.evaluate.baseline_policy`) or a run's learners,
        walked frozen greedy; a new policy each trial.
    direction : str
        One of :data:`DIRECTIONS` (``left``/``right`` for 3D robots only).
    duration_s, push_at_s, start_ns, step_ns, on_trial
        As for :func:`push_search`.

    Returns
    -------
    dict
        As :func:`push_search`'s; for agents also ``choices``: every distinct touchdown
        decision over all the trials, (end ahead of the hip, end outward of the body) in m,
        sorted (a rule's part, for the plane it decides, is its value at the touchdown).
    """
    config = config.replace(
        random_start=False,
        success_walk_s=float(duration_s),
        pushes_max_ns=0.0,
        lateral_pushes_max_ns=0.0,
    )
    task = WalkingTask(config)
    (direction,) = directions_of(task.robot, direction)
    _check_search(duration_s, push_at_s, start_ns, step_ns)
    agents = isinstance(policy, list)
    source = [p.state_dict() for p in policy] if agents else str(policy)
    make_policy = policy_maker(source, task)
    rng = np.random.default_rng(0)  # drawn from by nothing: the start is fixed, the push given
    pushless = task.conditions(rng)
    chosen: set[tuple[float, float]] = set()

    def walked(push: Push) -> tuple[bool, float, str]:
        conditions = replace(pushless, pushes=(push,))
        placement = _ChoiceLog(make_policy(), chosen) if agents else make_policy()
        episode = task.run_episode(placement, rng, conditions=conditions)
        failure = episode.failure
        return failure is not None, episode.walk_s, failure.reason if failure else ""

    out = _search(walked, direction, push_at_s, start_ns, step_ns, on_trial)
    if agents:
        out["choices"] = sorted(chosen)
    return out


class _ChoiceLog:
    """A placement policy that is ``policy`` and keeps, in ``chosen``, every touchdown decision
    it makes as (end ahead of the hip, end outward of the body), in m rounded to 1e-6 (an
    agent's action grid is far coarser). Only for agents: a baseline the controller's kernel
    runs itself must keep its type."""

    def __init__(self, policy: FootPlacementPolicy, chosen: set[tuple[float, float]]) -> None:
        self._policy = policy
        self._chosen = chosen

    def choose(self, state: TouchdownState) -> SwingParameters:
        swing = self._policy.choose(state)
        ends = (swing.end_ahead_of_hip_m, abs(swing.end_left_of_hip_m))
        self._chosen.add(tuple(round(float(x), 6) for x in ends))
        return swing

    def __getattr__(self, name: str) -> object:
        return getattr(self._policy, name)


def largest_lateral_push(config: TWRLConfig, policy: str | list[QLearner], **search: float) -> dict:
    """The largest sideways push the policy survives, each way (:func:`policy_push_search`).

    Returns
    -------
    dict
        ``left_ns`` and ``right_ns`` (each the largest survived, None when the first push
        fells it), ``largest_lateral_push_ns`` (the smaller of the two: survived either way;
        None when either is None) and ``trials`` per direction; for agents ``choices``, of
        both directions' searches together.
    """
    out = {d: policy_push_search(config, policy, d, **search) for d in ("left", "right")}
    left, right = (out[d]["largest_survived_ns"] for d in ("left", "right"))
    both = None if left is None or right is None else min(left, right)
    result = {
        "left_ns": left,
        "right_ns": right,
        "largest_lateral_push_ns": both,
        "trials": {d: out[d]["trials"] for d in out},
    }
    if "choices" in out["left"]:
        pairs = {tuple(c) for d in out for c in out[d]["choices"]}
        result["choices"] = [list(c) for c in sorted(pairs)]
    return result
