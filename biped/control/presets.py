"""Named, tuned controllers: the ones the command line and the examples ask for by name.

``double-support`` is the original Turkey Walking (speed by a horizontal damper in double
support, the same swing every step); ``fixed``, ``raibert`` and ``capture-point`` control speed by
foot placement. A 3D robot (M2) walks under :class:`~biped.control.turkey3d.TurkeyWalking3D` with
the placements of :data:`CONTROLLER_NAMES_3D`, each a sagittal policy beside a lateral rule.
"""

from __future__ import annotations

from dataclasses import replace

from biped.control.lateral_placement import (
    FixedLateral,
    InstantaneousCapturePoint,
    M2ReferenceLateral,
    RaibertLateral,
    SpatialPlacement,
)
from biped.control.placement import (
    CapturePointPlacement,
    FixedPlacement,
    FootPlacementPolicy,
    RaibertPlacement,
)
from biped.control.turkey import TurkeyParameters, TurkeyWalking
from biped.control.turkey3d import Turkey3DParameters, TurkeyWalking3D
from biped.robots.robot import Robot

CONTROLLER_NAMES = ("double-support", "fixed", "raibert", "capture-point")
#: The controllers of a 3D robot.
CONTROLLER_NAMES_3D = ("fixed", "raibert", "capture-point", "m2-reference")
#: Swing time of the 3D presets (s), and the stance time their rules assume (s).
SWING_TIME_3D_S = 0.35
STANCE_TIME_3D_S = 0.4

#: The fastest walk a command or a config may ask for (m/s); Turkey Walking tracks 0.1 to
#: 1.6 m/s.
MAX_SPEED_MPS = 2.0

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


def placement_policy_3d(name: str) -> SpatialPlacement | InstantaneousCapturePoint:
    """The two-plane placement of 3D preset ``name`` (one of :data:`CONTROLLER_NAMES_3D`)."""
    if name == "fixed":
        return SpatialPlacement(FixedPlacement(0.15, SWING_TIME_3D_S), FixedLateral())
    raibert = RaibertPlacement(
        gain_s=0.3,
        stance_time_s=STANCE_TIME_3D_S,
        swing_time_s=SWING_TIME_3D_S,
        integral_gain_m_per_mps=PLACEMENT_INTEGRAL_GAIN_M_PER_MPS,
        min_end_m=-0.1,
        max_end_m=0.4,
    )
    if name == "raibert":
        return SpatialPlacement(raibert, RaibertLateral(gain_s=0.3))
    if name == "capture-point":
        return InstantaneousCapturePoint(swing_time_s=SWING_TIME_3D_S)
    if name == "m2-reference":
        return SpatialPlacement(raibert, M2ReferenceLateral())
    raise ValueError(
        f"controller must be one of {', '.join(CONTROLLER_NAMES_3D)} for a 3D robot; got {name!r}"
    )


def make_controller_3d(
    robot: Robot,
    name: str,
    speed_mps: float,
    params: Turkey3DParameters | None = None,
    control_period_s: float = 1e-3,
) -> TurkeyWalking3D:
    """3D Turkey Walking with the placement of preset ``name`` at desired speed ``speed_mps``."""
    base = params if params is not None else Turkey3DParameters()
    return TurkeyWalking3D(
        robot,
        replace(base, desired_speed_mps=float(speed_mps)),
        placement_policy_3d(name),
        control_period_s=control_period_s,
    )
