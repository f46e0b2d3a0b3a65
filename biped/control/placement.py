"""Foot-placement policies: at each touchdown, choose the next swing's parameters.

One small interface, :class:`FootPlacementPolicy`: given the :class:`TouchdownState` right after a
foot lands, return :class:`SwingParameters` (where the next swing ankle ends relative to the hip,
and how long the swing takes). The analytic baselines live here; learning adds its own policy
through the same interface.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

from biped.robots.build import GRAVITY_MPS2


@dataclass(frozen=True)
class TouchdownState:
    """What a placement policy sees, right after a swing foot lands.

    Attributes
    ----------
    t_s : float
        Time of the touchdown (s).
    hip_speed_mps : float
        Horizontal hip velocity v_hip_x+ (m/s).
    hip_height_m : float
        Hip height above the landed sole (m).
    landed_ankle_ahead_of_hip_m : float
        Horizontal position of the landed ankle relative to the hip, d_ha_x+ (m).
    step_length_m : float
        Horizontal distance from the other ankle to the landed ankle, d_step+ (m).
    last_stance_time_s : float
        Duration of the last support phase of the other leg (s), or a nominal value at the start.
    desired_speed_mps : float
        The commanded walking speed (m/s).
    com_ahead_of_hip_m : float
        Horizontal position of the centre of mass relative to the hip (m).
    step_mean_speed_mps : float
        Mean hip speed since the previous touchdown (m/s); the touchdown speed at the first one.
    hip_lateral_speed_mps : float
        Lateral hip velocity v_y, + left (m/s); 0 for planar robots. The frontal-plane fields
        below are 0 for planar robots too, and their policies ignore them.
    step_mean_lateral_speed_mps : float
        Mean lateral hip speed since the previous touchdown (m/s): over a step the sway cancels,
        and what is left is the drift.
    com_left_of_hip_m : float
        Lateral position of the centre of mass relative to the hip (body origin), + left (m).
    landed_ankle_left_of_hip_m : float
        Lateral position of the landed (now stance) ankle relative to the hip (m).
    swing_hip_left_of_hip_m : float
        Lateral position of the next swing leg's hip joint relative to the body origin (m):
        + for a left swing, - for a right one; its sign says which leg swings next.
    body_roll_rad, body_roll_rate_radps : float
        Body roll (about +x, rad) and its rate (rad/s).
    lateral_offset_m : float
        The body origin's distance from the walking line (the start's position along the
        desired heading), + left (m); 0 for planar robots.
    ground_slope_rad : float
        The slope of the ground under the landed ankle, as the robot knows it (rad, positive
        uphill): 0 unless the controller is given the ground (``TurkeyWalking(...,
        known_terrain=...)``); the controller knows nothing of the ground by default.
    next_rise_m, next_riser_ahead_m : float
        The first riser ahead of the landed ankle, as the robot knows it: its rise (m,
        negative down) and how far ahead of the ankle it starts (m); 0 and 0 unless the
        controller is told them (``TurkeyWalking(..., known_riser=...)``).
    """

    t_s: float
    hip_speed_mps: float
    hip_height_m: float
    landed_ankle_ahead_of_hip_m: float
    step_length_m: float
    last_stance_time_s: float
    desired_speed_mps: float
    com_ahead_of_hip_m: float = 0.0
    step_mean_speed_mps: float = 0.0
    hip_lateral_speed_mps: float = 0.0
    step_mean_lateral_speed_mps: float = 0.0
    com_left_of_hip_m: float = 0.0
    landed_ankle_left_of_hip_m: float = 0.0
    swing_hip_left_of_hip_m: float = 0.0
    body_roll_rad: float = 0.0
    body_roll_rate_radps: float = 0.0
    lateral_offset_m: float = 0.0
    ground_slope_rad: float = 0.0
    next_rise_m: float = 0.0
    next_riser_ahead_m: float = 0.0


@dataclass(frozen=True)
class SwingParameters:
    """The parameters of one swing.

    Attributes
    ----------
    end_ahead_of_hip_m : float
        Horizontal end position of the swing ankle relative to the hip (m).
    swing_time_s : float
        Duration of the swing trajectory (s).
    end_left_of_hip_m : float
        Lateral end position of the swing ankle relative to the hip (the body origin, the middle
        of the hip line), + left (m); planar robots ignore it.
    """

    end_ahead_of_hip_m: float
    swing_time_s: float
    end_left_of_hip_m: float = 0.0

    def __post_init__(self) -> None:
        if not math.isfinite(self.end_left_of_hip_m):
            raise ValueError(
                f"SwingParameters.end_left_of_hip_m must be finite, got {self.end_left_of_hip_m!r}"
            )
        if not math.isfinite(self.end_ahead_of_hip_m):
            raise ValueError(
                "SwingParameters.end_ahead_of_hip_m must be finite, "
                f"got {self.end_ahead_of_hip_m!r}"
            )
        if not (math.isfinite(self.swing_time_s) and self.swing_time_s > 0.0):
            raise ValueError(
                f"SwingParameters.swing_time_s must be positive, got {self.swing_time_s!r}"
            )


class FootPlacementPolicy(Protocol):
    """Chooses the next swing at each touchdown."""

    def choose(self, state: TouchdownState) -> SwingParameters:
        """The parameters of the next swing."""
        ...


def _clip(x: float, low: float, high: float) -> float:
    return low if x < low else high if x > high else x


@dataclass(frozen=True)
class FixedPlacement:
    """The same swing every step.

    Attributes
    ----------
    end_ahead_of_hip_m : float
        End position of the swing ankle relative to the hip (m).
    swing_time_s : float
        Swing time (s).
    """

    end_ahead_of_hip_m: float = 0.2
    swing_time_s: float = 0.35

    def choose(self, state: TouchdownState) -> SwingParameters:
        """Always the same parameters."""
        return SwingParameters(self.end_ahead_of_hip_m, self.swing_time_s)


class SpeedIntegral:
    """The sum over steps of the mean-speed error, clipped (anti-windup); :meth:`update` adds
    a step's error (not at the first touchdown, nor when ``step_length_m`` is 0: no step).

    A gait's true neutral point is not the model's: the swing leg, the double support and the
    ankle all push too. Summing the error of each step's mean speed moves the foot until the
    mean speed is the desired one.
    """

    def __init__(self, gain_m_per_mps: float, limit_mps: float) -> None:
        self.gain = float(gain_m_per_mps)
        self.limit = float(limit_mps)
        self.total = 0.0

    def reset(self) -> None:
        self.total = 0.0

    def update(self, state: TouchdownState) -> float:
        if state.step_length_m != 0.0:
            self.total += state.step_mean_speed_mps - state.desired_speed_mps
            self.total = _clip(self.total, -self.limit, self.limit)
        return self.gain * self.total


@dataclass(eq=False)
class _FeedbackPlacement:
    """What Raibert's and the capture-point rule share: gains, limits, the summed speed error.

    Subclasses redeclare only the fields whose defaults differ.
    """

    gain_s: float
    stance_time_s: float
    swing_time_s: float = 0.35
    integral_gain_m_per_mps: float = 0.0
    integral_limit_mps: float = 5.0
    min_end_m: float = -0.05
    max_end_m: float = 0.25
    integral: SpeedIntegral = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.integral = SpeedIntegral(self.integral_gain_m_per_mps, self.integral_limit_mps)

    def reset(self) -> None:
        """Forget the summed speed error (a new walk)."""
        self.integral.reset()

    def _swing(self, x_m: float, state: TouchdownState) -> SwingParameters:
        """The swing to ``x_m`` plus the summed-error term, clipped to the reach."""
        x_m += self.integral.update(state)
        return SwingParameters(_clip(x_m, self.min_end_m, self.max_end_m), self.swing_time_s)


@dataclass(eq=False)
class RaibertPlacement(_FeedbackPlacement):
    """Raibert's rule: the foot ahead of the hip by ``v T_st / 2 + k (v - v_d)``.

    ``v T_st / 2`` is the neutral point (the hip passes over the foot at mid-stance, so the stance
    neither speeds nor slows the robot); the second term moves the foot ahead when too fast. An
    optional third term ``k_i sum(v_step - v_d)`` sums each step's mean-speed error, so that the
    mean speed settles at ``v_d`` even where this robot's neutral point is not ``v T_st / 2``.

    Parameters
    ----------
    gain_s : float
        k (m per m/s).
    stance_time_s : float
        T_st (s); if 0, the last measured stance time is used.
    swing_time_s : float
        Swing time (s).
    integral_gain_m_per_mps : float
        k_i (m per m/s, per step); 0 for Raibert's rule alone.
    integral_limit_mps : float
        Anti-windup bound of the summed error (m/s).
    min_end_m, max_end_m : float
        The end position is clipped to this range (m).
    """

    gain_s: float = 0.3
    stance_time_s: float = 0.2

    def choose(self, state: TouchdownState) -> SwingParameters:
        """Raibert's end position."""
        return self._swing(self._raibert_m(state), state)

    def follow(self, state: TouchdownState) -> SwingParameters:
        """Raibert's end position for the state now, during a swing: the summed step error
        is held (it changes only at touchdowns, in :meth:`choose`)."""
        x = self._raibert_m(state) + self.integral.gain * self.integral.total
        return SwingParameters(_clip(x, self.min_end_m, self.max_end_m), self.swing_time_s)

    def rule_m(self, state: TouchdownState) -> float:
        """Raibert's end position for ``state`` alone (m): ``v T_st / 2 + k (v - v_d)``, without
        the summed step error and unclipped (what a residual action set corrects,
        :class:`~biped.tasks.actions.ActionSet`)."""
        return self._raibert_m(state)

    def _raibert_m(self, state: TouchdownState) -> float:
        t_st = self.stance_time_s if self.stance_time_s > 0.0 else state.last_stance_time_s
        v = state.hip_speed_mps
        return v * t_st / 2.0 + self.gain_s * (v - state.desired_speed_mps)


@dataclass(eq=False)
class CapturePointPlacement(_FeedbackPlacement):
    """The capture point of the linear inverted pendulum, offset for steady walking.

    The capture point ``x + v sqrt(z0 / g)`` is where a foot stops the pendulum. To keep walking at
    ``v_d`` the foot lands behind it by the offset of a periodic pendulum gait with stance time
    ``T``, ``v_d sqrt(z0 / g) (1 - tanh(T / 2 sqrt(g / z0)))``, and a term ``k (v - v_d)`` corrects
    the speed (plus, optionally, the summed step error as in :class:`RaibertPlacement`)::

        x_end = x_com + v sqrt(z0 / g) - offset(v_d) + k (v - v_d) + k_i sum(v_step - v_d)

    Parameters
    ----------
    gain_s : float
        k (m per m/s).
    stance_time_s : float
        T of the periodic gait the offset assumes (s).
    swing_time_s : float
        Swing time (s).
    integral_gain_m_per_mps, integral_limit_mps : float
        As in :class:`RaibertPlacement`.
    min_end_m, max_end_m : float
        The end position is clipped to this range (m).
    """

    gain_s: float = 0.1
    stance_time_s: float = 0.5

    def choose(self, state: TouchdownState) -> SwingParameters:
        """End position at the offset capture point."""
        tc = math.sqrt(max(state.hip_height_m, 0.1) / GRAVITY_MPS2)
        v = state.hip_speed_mps
        vd = state.desired_speed_mps
        offset = vd * tc * (1.0 - math.tanh(self.stance_time_s / (2.0 * tc)))
        x = state.com_ahead_of_hip_m + v * tc - offset + self.gain_s * (v - vd)
        return self._swing(x, state)
