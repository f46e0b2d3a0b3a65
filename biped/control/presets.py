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
    FollowingPlacement,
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
#: Raibert's sagittal gain k on M2 (m per m/s): the foot, followed through the swing, lands
#: at ``v T/2 + k (v - v_d)`` ahead of the hip (plus the summed step error). On M2's linear
#: pendulum (``w = sqrt(g / z0) = 3.27 /s``, stance ``T = 0.4 s``) a foot at ``K v`` from the
#: body at each touchdown changes a speed error by ``cosh(w T) - K w sinh(w T)`` per step:
#: stable for ``0.18 s < K < 0.53 s``, dead-beat at ``K = coth(w T) / w = 0.35 s``, so
#: ``k = 0.35 - T/2 = 0.15``. Measured at 0.5 m/s, every k from 0 to 0.2 walks 20 s.
RAIBERT_GAIN_3D_S = 0.15
#: Raibert's lateral gain k_y on M2 (m per m/s): the foot lands ``y_hip + k_y v_y`` from the
#: body, ``y_hip`` the swing hip's lateral offset, ``v_y`` the lateral speed as the foot lands
#: (followed through the swing). The frontal pendulum has the sagittal band (0.18 to 0.53 s);
#: 0.25 sits inside it, with the periodic gait's half width
#: ``y_hip / (1 - k_y w tanh(w T / 2)) = 0.17 m``. Measured at 0.5 m/s, every k_y from 0.1 to
#: 0.45 walks 20 s (the stance ankle's roll torque damps the sway too).
RAIBERT_LATERAL_GAIN_3D_S = 0.25
#: The reference M2 rule's gain c_y on the body's lateral distance from the stance foot's
#: inner heel (rad/m). With IHMC's 2 rad/m M2 fell at 3.5 s here (0.5 m/s): from the first
#: step the steps alternated wide and narrow (0.23 m, then 0.09 m outward of the body) and the
#: body drifted to one side ever faster (0.2 to 1 m/s). Measured at 0.5 m/s, c_y = 0, 0.5, 1
#: and 1.5 walk 20 s; 1 drifted and rolled least. IHMC's velocity gain (0.359 rad per m/s) and
#: roll offset (-0.047 rad) are kept.
M2_REFERENCE_OFFSET_GAIN_RAD_PER_M = 1.0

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
    """The two-plane placement of 3D preset ``name`` (one of :data:`CONTROLLER_NAMES_3D`).

    ``raibert`` and ``m2-reference`` follow the body through the swing
    (:class:`~biped.control.lateral_placement.FollowingPlacement`): decided once at the
    touchdown from a state 0.35 s old, both fell within 2 to 4 s, the body's sway and speed
    having grown by the pendulum's ``e^(w T)`` (3.7 over a 0.4 s stance) in the meantime.
    """
    if name == "fixed":
        return SpatialPlacement(FixedPlacement(0.15, SWING_TIME_3D_S), FixedLateral())
    raibert = RaibertPlacement(
        gain_s=RAIBERT_GAIN_3D_S,
        stance_time_s=STANCE_TIME_3D_S,
        swing_time_s=SWING_TIME_3D_S,
        integral_gain_m_per_mps=PLACEMENT_INTEGRAL_GAIN_M_PER_MPS,
        min_end_m=-0.1,
        max_end_m=0.4,
    )
    if name == "raibert":
        lateral = RaibertLateral(gain_s=RAIBERT_LATERAL_GAIN_3D_S, use_step_mean_speed=False)
        return FollowingPlacement(raibert, lateral)
    if name == "capture-point":
        # Without the summed step error: with it (0.05) the speed came out at the command to
        # 0.001 m/s instead of 0.06-0.08 m/s over, but the largest pushes survived fell from
        # 10, 10, 10, 7 N s (forward, back, left, right) to 7, 7, 8, 5.
        return InstantaneousCapturePoint(swing_time_s=SWING_TIME_3D_S)
    if name == "m2-reference":
        reference = M2ReferenceLateral(
            stance_offset_gain_rad_per_m=M2_REFERENCE_OFFSET_GAIN_RAD_PER_M
        )
        return FollowingPlacement(raibert, reference)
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
