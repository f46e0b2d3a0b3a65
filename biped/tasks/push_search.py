"""The largest push a walking robot survives, per direction: larger pushes until it falls.

Each trial walks a preset controller from the standard start for the same time, with one push
on the trunk at the same moment (:class:`~biped.tasks.conditions.Push`, 0.1 s long); the
impulse starts at :data:`START_NS` and grows by :data:`STEP_NS` until a walk falls. The largest
impulse walked through is the answer for that direction. One push time means one phase of the
gait: a robot pushed at another instant of its step may take more or less.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from biped.control.presets import make_controller, make_controller_3d
from biped.robots.robot import Robot
from biped.tasks.conditions import MAX_PUSH_NS, Push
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

    Returns
    -------
    dict
        ``direction``, ``largest_survived_ns`` (None when the first push already fells it),
        ``fell_at_ns`` (None when no push up to :data:`~biped.tasks.conditions.MAX_PUSH_NS`
        fells it) and ``trials``: per impulse ``impulse_ns``, ``fell``, ``walked_s``,
        ``fall_reason``.
    """
    (direction,) = directions_of(robot, direction)
    if not (math.isfinite(duration_s) and duration_s > push_at_s >= 0.0):
        raise ValueError(
            f"duration_s must be longer than the push's time {push_at_s} s, got {duration_s!r}"
        )
    if not (math.isfinite(start_ns) and 0.0 < start_ns <= MAX_PUSH_NS):
        raise ValueError(f"start_ns must be in (0, {MAX_PUSH_NS:g}] N s, got {start_ns!r}")
    if not (math.isfinite(step_ns) and step_ns > 0.0):
        raise ValueError(f"step_ns must be a positive impulse (N s), got {step_ns!r}")
    ux, uy = DIRECTIONS[direction]
    make = make_controller if robot.planar else make_controller_3d
    trials: list[dict] = []
    largest = None
    fell_at = None
    n = 0
    while (impulse := start_ns + n * step_ns) <= MAX_PUSH_NS + 1e-9:
        push = Push(push_at_s, ux * impulse, uy * impulse)
        result = walk(robot, make(robot, controller_name, speed_mps), duration_s, pushes=[push])
        trial = {
            "impulse_ns": impulse,
            "fell": result.fell,
            "walked_s": round(result.walked_s, 3),
            "fall_reason": result.fall_reason,
        }
        trials.append(trial)
        if on_trial is not None:
            on_trial({"direction": direction, **trial})
        if result.fell:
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
