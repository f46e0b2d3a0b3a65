"""What a trial walks in besides its start: the ground, the pushes, the speed command.

Each trial of a learning run (and each episode of an evaluation) draws its conditions from one
generator, in a fixed order: the start (:mod:`biped.tasks.starts`), then the terrain (only random
slopes draw: a new ground every trial), then the pushes (:func:`draw_pushes`), then the speed
commands (:func:`draw_speed_commands`). A condition that a config leaves at its default draws
nothing, so a default run's generator, and every number of it, are what they were before these
conditions existed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from biped.dynamics.simulator import Simulator
from biped.dynamics.terrain import Terrain
from biped.tasks.starts import Start

#: How long a push lasts (s); its force is the impulse over this time.
PUSH_DURATION_S = 0.1
#: The body pushes act on, at its centre of mass: the trunk.
PUSH_BODY = "body"
#: The largest impulse a push may have, per component (N s): 3.5 m/s to Spring Flamingo.
MAX_PUSH_NS = 50.0


@dataclass(frozen=True)
class Push:
    """A push on the trunk: an impulse spread over :data:`PUSH_DURATION_S`.

    Attributes
    ----------
    start_s : float
        When it starts, in seconds of the walk (s).
    impulse_x_ns : float
        Forward (positive) or backward impulse (N s).
    impulse_y_ns : float
        Sideways impulse (N s, to the left positive); 3D robots only.
    """

    start_s: float
    impulse_x_ns: float
    impulse_y_ns: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.start_s) and self.start_s >= 0.0):
            raise ValueError(f"a push's start_s must be a time >= 0 s, got {self.start_s!r}")
        for name in ("impulse_x_ns", "impulse_y_ns"):
            value = getattr(self, name)
            if not (math.isfinite(value) and abs(value) <= MAX_PUSH_NS):
                raise ValueError(
                    f"a push's {name} must be in [-{MAX_PUSH_NS:g}, {MAX_PUSH_NS:g}] N s, "
                    f"got {value!r}"
                )

    def apply(self, sim: Simulator) -> None:
        """Schedule it on ``sim`` (after its reset: a reset drops scheduled forces)."""
        impulse = (self.impulse_x_ns, self.impulse_y_ns, 0.0)
        sim.apply_push(PUSH_BODY, impulse, self.start_s, PUSH_DURATION_S)

    def to_dict(self) -> dict:
        """JSON-ready."""
        return {
            "t_s": self.start_s,
            "impulse_x_ns": self.impulse_x_ns,
            "impulse_y_ns": self.impulse_y_ns,
        }


def parse_push(text: str, name: str = "--push") -> Push:
    """The push of ``T_S:IMPULSE_X_NS`` or ``T_S:IMPULSE_X_NS:IMPULSE_Y_NS``.

    Raises
    ------
    ValueError
        Naming ``name`` and the form, for anything else or a number out of range.
    """
    parts = str(text).split(":")
    if len(parts) not in (2, 3):
        raise ValueError(f"{name} must be T_S:IMPULSE_X_NS[:IMPULSE_Y_NS], got {text!r}")
    try:
        numbers = [float(p) for p in parts]
    except ValueError:
        raise ValueError(f"{name} {text!r}: T_S and the impulses must be numbers") from None
    try:
        return Push(*numbers)
    except ValueError as err:
        raise ValueError(f"{name} {text!r}: {err}") from None


def draw_pushes(
    rng: np.random.Generator,
    max_ns: float,
    interval_s: tuple[float, float],
    walk_s: float,
    sideways: bool = False,
) -> tuple[Push, ...]:
    """Forward or backward pushes through a walk of ``walk_s``, drawn from ``rng``.

    The time to the first push and between pushes is uniform in ``interval_s``; each impulse is
    uniform in [-max_ns, max_ns] (its sign forward or backward; left or right with
    ``sideways``). For each push the interval is drawn, then the impulse; the drawing stops at
    the first push that would not end within the walk. Nothing is drawn when ``max_ns`` is 0.
    """
    if max_ns == 0.0:
        return ()
    low, high = interval_s
    pushes = []
    t = 0.0
    while True:
        t += float(rng.uniform(low, high))
        impulse = float(rng.uniform(-max_ns, max_ns))
        if t + PUSH_DURATION_S > walk_s:
            return tuple(pushes)
        pushes.append(Push(t, 0.0, impulse) if sideways else Push(t, impulse))


@dataclass(frozen=True)
class SpeedCommand:
    """The commanded walking speed from a time on.

    Attributes
    ----------
    t_s : float
        From when (s of the walk).
    speed_mps : float
        The speed commanded (m/s).
    """

    t_s: float
    speed_mps: float


def draw_speed_commands(
    rng: np.random.Generator,
    speed_range_mps: tuple[float, float],
    interval_s: tuple[float, float],
    walk_s: float,
) -> tuple[SpeedCommand, ...]:
    """The speed commands of a walk of ``walk_s``, drawn from ``rng``; () when off.

    The first command, at t = 0, is uniform in ``speed_range_mps``; it changes after a time
    uniform in ``interval_s`` to a new command uniform in the range, and so on: per change the
    interval, then the speed, until a change would come after the walk's end. An empty range
    (speed commands off) draws nothing.
    """
    if not speed_range_mps:
        return ()
    low, high = speed_range_mps
    commands = [SpeedCommand(0.0, float(rng.uniform(low, high)))]
    t = 0.0
    while True:
        t += float(rng.uniform(*interval_s))
        speed = float(rng.uniform(low, high))
        if t >= walk_s:
            return tuple(commands)
        commands.append(SpeedCommand(t, speed))


@dataclass(frozen=True)
class TrialConditions:
    """One trial's start and surroundings.

    Attributes
    ----------
    start : Start
        Posture and speed.
    terrain : Terrain
        The ground it walks on.
    pushes : tuple of Push
        The pushes on the trunk during the walk, in time order.
    speed_commands : tuple of SpeedCommand
        The commanded speeds, the first at t = 0, in time order; () without speed commands
        (the controller's own desired speed holds).
    """

    start: Start
    terrain: Terrain
    pushes: tuple[Push, ...] = ()
    speed_commands: tuple[SpeedCommand, ...] = ()
