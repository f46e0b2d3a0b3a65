"""Foot placement in the frontal plane, and the policy that places a 3D robot's foot in both planes.

A 3D robot's swing ends at ``(x, y)`` relative to its hip. :class:`SpatialPlacement` asks a
sagittal policy of :mod:`biped.control.placement` for ``x`` and the swing time, and a lateral rule
of this module for ``y`` (``SwingParameters.end_left_of_hip_m``), each reading its own plane of
the :class:`~biped.control.placement.TouchdownState`: the planes are decoupled, as the seed
assumes.

The lateral rules (``y`` is measured from the body origin, the middle of the hip line, + left):

- :class:`FixedLateral`: the foot under its hip, ``y = y_hip``.
- :class:`RaibertLateral`: ``y = y_hip + k_y v_y``, with ``v_y`` the lateral speed now
  (followed through the swing) or the step's mean lateral speed (decided at a touchdown, where
  the body still sways towards the new stance foot; over a step the sway cancels).
- :class:`CapturePointLateral`: the linear inverted pendulum predicted to the end of the stance,
  the foot at its capture point less the offset of a periodic gait of step width ``2 b``.
- :class:`InstantaneousCapturePoint` (both planes): the foot follows the body's capture point
  during the whole swing, asked again at every tick.
- :class:`M2ReferenceLateral`: the rule of IHMC's M2 controller, a swing-leg roll angle from the
  lateral velocity (0.359 rad per m/s) and the stance foot's lateral offset, turned into a foot
  position.

:class:`FollowingPlacement` is a :class:`SpatialPlacement` asked again at every tick of a swing,
so that the foot lands where its rules put it for the body as it is then.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Protocol

from biped.control.placement import (
    FootPlacementPolicy,
    SpeedIntegral,
    SwingParameters,
    TouchdownState,
)
from biped.robots.build import GRAVITY_MPS2


class LateralRule(Protocol):
    """Chooses the lateral end position of the next swing at each touchdown."""

    def end_left_of_hip_m(self, state: TouchdownState) -> float:
        """Lateral end of the swing ankle relative to the body origin (m, + left)."""
        ...


def _side(state: TouchdownState) -> float:
    """+1 when the left leg swings next, -1 for the right."""
    return 1.0 if state.swing_hip_left_of_hip_m >= 0.0 else -1.0


def _clip_width(y_m: float, state: TouchdownState, min_m: float, max_m: float) -> float:
    """Keep the foot between ``min_m`` and ``max_m`` outward of the body origin on its side."""
    side = _side(state)
    outward = side * y_m
    outward = min_m if outward < min_m else max_m if outward > max_m else outward
    return side * outward


@dataclass(frozen=True)
class FixedLateral:
    """The foot under its own hip, plus ``extra_width_m`` outward.

    Attributes
    ----------
    extra_width_m : float
        Outward offset beyond the hip (m).
    """

    extra_width_m: float = 0.0

    def end_left_of_hip_m(self, state: TouchdownState) -> float:
        """The hip's lateral offset (and the extra width)."""
        return state.swing_hip_left_of_hip_m + _side(state) * self.extra_width_m


@dataclass(frozen=True)
class RaibertLateral:
    """Raibert's rule in the frontal plane: ``y = y_hip + k_y v_y``, clipped to a width band.

    Decided once at a touchdown, ``v_y`` is best the mean lateral speed of the last step
    (``use_step_mean_speed``): the sway of a walk reverses in every stance, so the speed at
    the touchdown says where the body sways, not where it drifts. Followed through the swing
    (:class:`FollowingPlacement`), ``v_y`` is the speed now, and the rule places the foot for
    the sway as the foot lands: on the frontal pendulum's periodic gait the feet land
    ``b = y_hip / (1 - k_y w tanh(w T / 2))`` from the body, and a sway error changes by
    ``cosh(w T) - k_y w sinh(w T)`` per step.

    Attributes
    ----------
    gain_s : float
        k_y (m per m/s).
    min_outward_m, max_outward_m : float
        The foot stays this far outward of the body origin, at least and at most (m).
    use_step_mean_speed : bool
        ``v_y`` is the step's mean lateral speed (True) or the lateral speed now (False).
    """

    gain_s: float = 0.2
    min_outward_m: float = 0.03
    max_outward_m: float = 0.35
    use_step_mean_speed: bool = True

    def end_left_of_hip_m(self, state: TouchdownState) -> float:
        """Under the hip, moved towards where the body is going."""
        vy = (
            state.step_mean_lateral_speed_mps
            if self.use_step_mean_speed
            else state.hip_lateral_speed_mps
        )
        y = state.swing_hip_left_of_hip_m + self.gain_s * vy
        return _clip_width(y, state, self.min_outward_m, self.max_outward_m)


@dataclass(frozen=True)
class CapturePointLateral:
    """The capture point of the frontal linear inverted pendulum, at the end of the stance.

    From the touchdown state (centre of mass ``xi_0 = y_com - y_stance`` from the stance foot,
    velocity ``v_y``) the pendulum ``xi'' = w^2 xi``, ``w = sqrt(g / z0)``, is run for the stance
    time ``T``. A foot at the capture point ``y + v_y / w`` would stop the body; a periodic gait of
    half step width ``b`` lands ``b (1 - tanh(w T / 2))`` outward of it (on that gait the body is
    midway between the feet at each touchdown, with ``|v_y| = b w tanh(w T / 2)``)::

        y_end = v_y(T) / w + side b (1 - tanh(w T / 2)) + k (v_y(T) - 0)

    relative to the centre of mass at the end of the stance.

    Attributes
    ----------
    stance_time_s : float
        T (s).
    half_width_m : float
        b (m); 0 takes the swing hip's lateral offset.
    gain_s : float
        k (m per m/s).
    min_outward_m, max_outward_m : float
        Width band, as in :class:`RaibertLateral`.
    """

    stance_time_s: float = 0.4
    half_width_m: float = 0.0
    gain_s: float = 0.0
    min_outward_m: float = 0.03
    max_outward_m: float = 0.35

    def end_left_of_hip_m(self, state: TouchdownState) -> float:
        """Where the predicted pendulum's periodic gait puts the foot."""
        w = math.sqrt(GRAVITY_MPS2 / max(state.hip_height_m, 0.1))
        wt = w * self.stance_time_s
        xi0 = state.com_left_of_hip_m - state.landed_ankle_left_of_hip_m
        v0 = state.hip_lateral_speed_mps
        _, v_end = _pendulum_end(xi0, v0, w, self.stance_time_s)
        b = self.half_width_m if self.half_width_m > 0.0 else abs(state.swing_hip_left_of_hip_m)
        side = _side(state)
        y = v_end / w + side * b * (1.0 - math.tanh(0.5 * wt)) + self.gain_s * v_end
        return _clip_width(
            y + state.com_left_of_hip_m, state, self.min_outward_m, self.max_outward_m
        )


@dataclass(frozen=True)
class M2ReferenceLateral:
    """The frontal rule of IHMC's M2 controller, as a foot position.

    The reference sets the swing hip's roll so that the leg's angle in the world is
    ``side (roll_offset + c_y d) + k_v v_y`` (its hip-roll target is that minus the body roll),
    where ``d`` is the lateral distance of the body origin from the stance foot's inner heel,
    positive towards the swing side. Here the angle is turned into the lateral end position
    ``y_hip + L sin(angle)`` of a leg of length ``L``. The defaults are IHMC's (its
    ``yd_gain``, ``ceny_gain``, ``swing_roll_off``), which apply the rule through the last part
    of the swing (their STRAIGHTEN state): use it in a :class:`FollowingPlacement`.

    Attributes
    ----------
    velocity_gain_rad_per_mps : float
        k_v, 0.359 rad per m/s in the reference.
    stance_offset_gain_rad_per_m : float
        c_y (rad/m), 2 in the reference.
    roll_offset_rad : float
        Outward offset of the swing leg (rad), -0.047 in the reference (inward).
    leg_length_m : float
        L, hip to ankle (m); 0 takes the touchdown's hip height.
    heel_inset_m : float
        The stance foot's inner heel lies this far inward of its ankle (m): M2's half sole
        width, 0.0445 m.
    min_outward_m, max_outward_m : float
        Width band, as in :class:`RaibertLateral`.
    """

    velocity_gain_rad_per_mps: float = 0.359
    stance_offset_gain_rad_per_m: float = 2.0
    roll_offset_rad: float = -0.047
    leg_length_m: float = 0.0
    heel_inset_m: float = 0.0445
    min_outward_m: float = 0.03
    max_outward_m: float = 0.35

    def end_left_of_hip_m(self, state: TouchdownState) -> float:
        """The reference's swing-leg roll angle, as a foot position."""
        side = _side(state)
        d = -side * state.landed_ankle_left_of_hip_m - self.heel_inset_m
        angle = (
            side * (self.roll_offset_rad + self.stance_offset_gain_rad_per_m * d)
            + self.velocity_gain_rad_per_mps * state.hip_lateral_speed_mps
        )
        length = self.leg_length_m if self.leg_length_m > 0.0 else state.hip_height_m
        y = state.swing_hip_left_of_hip_m + length * math.sin(angle)
        return _clip_width(y, state, self.min_outward_m, self.max_outward_m)


def _pendulum_end(xi0_m: float, v0_mps: float, w: float, t_s: float) -> tuple[float, float]:
    """Position and velocity of ``xi'' = w^2 xi`` after ``t_s`` from ``(xi0_m, v0_mps)``."""
    c, s = math.cosh(w * t_s), math.sinh(w * t_s)
    return xi0_m * c + v0_mps / w * s, xi0_m * w * s + v0_mps * c


@dataclass(eq=False)
class PendulumCapturePoint:
    """Sagittal placement at the capture point of the pendulum predicted to the end of the stance.

    As :class:`CapturePointLateral`, but forward: from the touchdown state (centre of mass
    ``xi_0`` ahead of the stance ankle, speed ``v``), the pendulum is run for the stance time
    ``T``; the foot lands at that state's capture point less the offset of a periodic gait at
    ``v_d``, plus ``k (v(T) - v_d)``::

        x_end = xi(T) - xi_stance + v(T) / w - v_d / w (1 - tanh(w T / 2)) + k (v(T) - v_d)

    relative to the hip at the end of the stance (``xi(T) - xi_stance`` is the centre of mass's
    lead on the hip, taken as at the touchdown).

    Attributes
    ----------
    stance_time_s, swing_time_s : float
        T of the prediction and the swing time it asks for (s).
    gain_s : float
        k (m per m/s).
    min_end_m, max_end_m : float
        The end position is clipped to this range (m).
    """

    stance_time_s: float = 0.4
    swing_time_s: float = 0.35
    gain_s: float = 0.1
    min_end_m: float = -0.1
    max_end_m: float = 0.45

    def choose(self, state: TouchdownState) -> SwingParameters:
        """The predicted capture point, offset for walking at v_d."""
        w = math.sqrt(GRAVITY_MPS2 / max(state.hip_height_m, 0.1))
        xi0 = state.com_ahead_of_hip_m - state.landed_ankle_ahead_of_hip_m
        _, v_end = _pendulum_end(xi0, state.hip_speed_mps, w, self.stance_time_s)
        vd = state.desired_speed_mps
        offset = vd / w * (1.0 - math.tanh(0.5 * w * self.stance_time_s))
        x = state.com_ahead_of_hip_m + v_end / w - offset + self.gain_s * (v_end - vd)
        x = self.min_end_m if x < self.min_end_m else self.max_end_m if x > self.max_end_m else x
        return SwingParameters(x, self.swing_time_s)


@dataclass(eq=False)
class InstantaneousCapturePoint:
    """Both planes at once: the swing foot follows the body's instantaneous capture point.

    Asked at a touchdown (:meth:`choose`) and again at every tick of the swing (:meth:`update`,
    with the current state in a :class:`~biped.control.placement.TouchdownState`), it puts the
    swing ankle, relative to the hip, at the capture point ``v / w`` of each plane less the
    offset of a periodic gait of stance time ``T``::

        x_end = v_x / w - v_d / w (1 - tanh(w T / 2)) + k (v_x - v_d) + k_i sum(v_step - v_d)
        y_end = v_y / w + side b (1 - tanh(w T / 2))

    (the sagittal line is :class:`PendulumCapturePoint`'s at ``T = 0`` of prediction; the
    lateral one is :class:`CapturePointLateral`'s). Followed to the end of the swing, the foot
    lands at the capture point of the body as it is then, not as it was at the last touchdown.

    Attributes
    ----------
    stance_time_s, swing_time_s : float
        T of the offsets, and the swing time (s).
    gain_s : float
        k (m per m/s).
    half_width_m : float
        b (m).
    min_end_m, max_end_m : float
        The sagittal end is clipped to this range (m).
    min_outward_m, max_outward_m : float
        The lateral width band, as in :class:`RaibertLateral` (m).
    min_separation_m : float
        The swing ankle lands at least this far outward of the stance ankle (m): two soles
        closer than their width collide, and a foot that crosses the other's path trips it.
    line_time_constant_s : float
        When positive, the lateral capture point is taken of the velocity relative to
        ``-lateral_offset_m / line_time_constant_s`` (at most ``max_line_speed_mps``), which
        brings the body back to the walking line in about that time; 0 ignores the line.
    max_line_speed_mps : float
        Bound of that lateral velocity command (m/s).
    integral_gain_m_per_mps : float
        k_i (m per m/s, per step): the sum of each step's mean-speed error, added at the
        touchdowns (:meth:`choose`) and held during the swing, as in
        :class:`~biped.control.placement.RaibertPlacement`; 0 for the capture point alone.
    integral_limit_mps : float
        Anti-windup bound of the summed error (m/s).
    """

    stance_time_s: float = 0.3
    swing_time_s: float = 0.35
    gain_s: float = 0.1
    half_width_m: float = 0.14
    min_end_m: float = -0.1
    max_end_m: float = 0.45
    min_outward_m: float = 0.03
    max_outward_m: float = 0.35
    min_separation_m: float = 0.0
    line_time_constant_s: float = 0.0
    max_line_speed_mps: float = 0.1
    integral_gain_m_per_mps: float = 0.0
    integral_limit_mps: float = 5.0
    integral: SpeedIntegral = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.integral = SpeedIntegral(self.integral_gain_m_per_mps, self.integral_limit_mps)

    def reset(self) -> None:
        """Forget the summed speed error (a new walk)."""
        self.integral.reset()

    def choose(self, state: TouchdownState) -> SwingParameters:
        """The swing to the capture point of the state at the touchdown (the step's speed
        error is summed)."""
        self.integral.update(state)
        return self.update(state)

    def update(self, state: TouchdownState) -> SwingParameters:
        """The swing to the capture point of the state now."""
        w = math.sqrt(GRAVITY_MPS2 / max(state.hip_height_m, 0.1))
        shrink = 1.0 - math.tanh(0.5 * w * self.stance_time_s)
        vx, vd = state.hip_speed_mps, state.desired_speed_mps
        x = vx / w - vd / w * shrink + self.gain_s * (vx - vd)
        x += self.integral.gain * self.integral.total
        x = self.min_end_m if x < self.min_end_m else self.max_end_m if x > self.max_end_m else x
        vy = state.hip_lateral_speed_mps
        if self.line_time_constant_s > 0.0:
            vy_d = -state.lateral_offset_m / self.line_time_constant_s
            limit = self.max_line_speed_mps
            vy -= -limit if vy_d < -limit else limit if vy_d > limit else vy_d
        side = _side(state)
        y = vy / w + side * self.half_width_m * shrink
        y = _clip_width(y, state, self.min_outward_m, self.max_outward_m)
        if side * (y - state.landed_ankle_left_of_hip_m) < self.min_separation_m:
            y = state.landed_ankle_left_of_hip_m + side * self.min_separation_m
        return SwingParameters(x, self.swing_time_s, y)


class SpatialPlacement:
    """Foot placement in both planes: a sagittal policy for ``x`` and the swing time, a lateral
    rule for ``y``.

    Parameters
    ----------
    sagittal : FootPlacementPolicy
        For example :class:`~biped.control.placement.RaibertPlacement`.
    lateral : LateralRule
        For example :class:`RaibertLateral`.
    """

    def __init__(self, sagittal: FootPlacementPolicy, lateral: LateralRule) -> None:
        self.sagittal = sagittal
        self.lateral = lateral

    def reset(self) -> None:
        """Forget what the sagittal policy summed (a new walk)."""
        reset = getattr(self.sagittal, "reset", None)
        if reset is not None:
            reset()

    def choose(self, state: TouchdownState) -> SwingParameters:
        """The sagittal swing, with the lateral rule's end position."""
        swing = self.sagittal.choose(state)
        return replace(swing, end_left_of_hip_m=self.lateral.end_left_of_hip_m(state))


class FollowingPlacement(SpatialPlacement):
    """:class:`SpatialPlacement` asked again at every tick of a swing (:meth:`update`).

    The sagittal policy's ``follow`` method (for example
    :meth:`~biped.control.placement.RaibertPlacement.follow`) gives ``x`` for the state now, or
    its ``choose`` when it has none; the lateral rule reads the state now. The foot lands where
    the rule puts it for the body as it is at the landing, as Raibert's hopper placed its foot
    during flight from the speed then.
    """

    def update(self, state: TouchdownState) -> SwingParameters:
        """The swing for the state now."""
        follow = getattr(self.sagittal, "follow", None)
        swing = follow(state) if follow is not None else self.sagittal.choose(state)
        return replace(swing, end_left_of_hip_m=self.lateral.end_left_of_hip_m(state))
