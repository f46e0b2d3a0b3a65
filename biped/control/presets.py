"""Named, tuned controllers: the ones the command line and the examples ask for by name.

``double-support`` is the original Turkey Walking (speed by a horizontal damper in double
support, the same swing every step); ``fixed``, ``raibert`` and ``capture-point`` control speed by
foot placement.
"""

from __future__ import annotations

from dataclasses import replace

from biped.control.placement import (
    CapturePointPlacement,
    FixedPlacement,
    FootPlacementPolicy,
    RaibertPlacement,
)
from biped.control.turkey import TurkeyParameters, TurkeyWalking
from biped.robots.robot import Robot

CONTROLLER_NAMES = ("double-support", "fixed", "raibert", "capture-point")

#: Swing time of the presets (s).
SWING_TIME_S = 0.35
#: Integral gain of the placement presets (m per m/s, per step): this gait's neutral point is
#: not the pendulum's, and summing each step's speed error finds it.
PLACEMENT_INTEGRAL_GAIN_M_PER_MPS = 0.05
#: Swing end of the original Turkey Walking and of the ``fixed`` policy (m ahead of the hip).
FIXED_END_M = 0.12


def placement_policy(name: str) -> FootPlacementPolicy:
    """The foot-placement policy of preset ``name`` (one of :data:`CONTROLLER_NAMES`)."""
    if name in ("double-support", "fixed"):
        return FixedPlacement(FIXED_END_M, SWING_TIME_S)
    if name == "raibert":
        return RaibertPlacement(
            swing_time_s=SWING_TIME_S, integral_gain_m_per_mps=PLACEMENT_INTEGRAL_GAIN_M_PER_MPS
        )
    if name == "capture-point":
        return CapturePointPlacement(
            swing_time_s=SWING_TIME_S, integral_gain_m_per_mps=PLACEMENT_INTEGRAL_GAIN_M_PER_MPS
        )
    raise ValueError(f"controller must be one of {', '.join(CONTROLLER_NAMES)}; got {name!r}")


def make_controller(
    robot: Robot,
    name: str,
    speed_mps: float,
    params: TurkeyParameters | None = None,
    control_period_s: float = 1e-3,
) -> TurkeyWalking:
    """Turkey Walking with the speed control of preset ``name`` at desired speed ``speed_mps``."""
    policy = placement_policy(name)
    base = params if params is not None else TurkeyParameters()
    mode = "double-support" if name == "double-support" else "placement"
    return TurkeyWalking(
        robot,
        replace(base, desired_speed_mps=float(speed_mps), speed_mode=mode),
        policy,
        control_period_s=control_period_s,
    )
