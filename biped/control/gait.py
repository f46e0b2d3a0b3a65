"""The per-leg gait state machine of Turkey Walking.

Each leg is in one of four states::

    SUPPORT --(heel unloads, leg behind, other foot down, time)--> TOE_OFF
    TOE_OFF --(foot unloaded or time)----------------------------> SWING
    SWING   --(swing phase over, no touchdown yet)---------------> LANDING
    SWING or LANDING --(heel loaded after the minimum swing time)--> SUPPORT

LANDING is the hold-and-extend tail of the swing: the leg keeps its end position and reaches down
until the heel finds the ground. Both legs in SUPPORT is double support.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from enum import IntEnum
from functools import cached_property

import numba
import numpy as np

from biped.validation import check_non_negative_fields


class LegState(IntEnum):
    """What a leg is doing."""

    SUPPORT = 0
    TOE_OFF = 1
    SWING = 2
    LANDING = 3


@dataclass(frozen=True)
class GaitParameters:
    """Thresholds of the state machine, each with its unit.

    Attributes
    ----------
    min_support_time_s : float
        SUPPORT -> TOE_OFF not before this time in support (s). Reference 0.25 s.
    toe_off_heel_force_n : float
        SUPPORT -> TOE_OFF only once the heel's normal force is below this (N). Reference 20 N.
    behind_m : float
        SUPPORT -> TOE_OFF only when the ankle is at least this far behind the hip (m).
    max_toe_off_time_s : float
        TOE_OFF -> SWING after this long at the latest (s).
    liftoff_force_n : float
        TOE_OFF -> SWING as soon as the foot's normal force is below this (N).
    min_swing_time_s : float
        SWING/LANDING -> SUPPORT not before this time since the leg left support (s).
    touchdown_heel_force_n : float
        SWING/LANDING -> SUPPORT once the heel's normal force exceeds this (N). Reference 15 N.
    """

    min_support_time_s: float = 0.25
    toe_off_heel_force_n: float = 20.0
    behind_m: float = 0.0
    max_toe_off_time_s: float = 0.08
    liftoff_force_n: float = 10.0
    min_swing_time_s: float = 0.2
    touchdown_heel_force_n: float = 15.0

    def __post_init__(self) -> None:
        check_non_negative_fields(self)

    @cached_property
    def thresholds(self) -> np.ndarray:
        """The fields as a (7,) array in their order: what :func:`leg_state_after` reads."""
        return np.array([getattr(self, f.name) for f in fields(self)], dtype=np.float64)


def next_leg_state(
    params: GaitParameters,
    state: int,
    time_in_state_s: float,
    time_since_support_s: float,
    heel_force_n: float,
    foot_force_n: float,
    ankle_ahead_of_hip_m: float,
    other_state: int,
    swing_time_s: float,
) -> int:
    """The state of one leg after this tick (plain ints, so it costs little per tick).

    Parameters
    ----------
    params : GaitParameters
        Thresholds.
    state, other_state : int
        :class:`LegState` of this leg and of the other leg.
    time_in_state_s : float
        Time spent in ``state`` (s).
    time_since_support_s : float
        Time since this leg left SUPPORT (s); the swing clock.
    heel_force_n, foot_force_n : float
        Normal force on this leg's heel and on the whole foot (N).
    ankle_ahead_of_hip_m : float
        Horizontal position of this leg's ankle relative to the hip (m); negative behind.
    swing_time_s : float
        Duration of the swing trajectory (s).
    """
    if state == LegState.SUPPORT:
        if (
            time_in_state_s >= params.min_support_time_s
            and other_state == LegState.SUPPORT
            and heel_force_n < params.toe_off_heel_force_n
            and ankle_ahead_of_hip_m < -params.behind_m
        ):
            return LegState.TOE_OFF
        return LegState.SUPPORT
    if state == LegState.TOE_OFF:
        if foot_force_n < params.liftoff_force_n or time_in_state_s >= params.max_toe_off_time_s:
            return LegState.SWING
        return LegState.TOE_OFF
    landed = (
        time_since_support_s >= params.min_swing_time_s
        and heel_force_n > params.touchdown_heel_force_n
    )
    if landed:
        return LegState.SUPPORT
    if state == LegState.SWING and time_since_support_s >= swing_time_s:
        return LegState.LANDING
    return state


@numba.njit(cache=True)
def enter_leg_state(
    leg: int,
    new_state: int,
    t_s: float,
    entered_s,
    left_support_s,
    support_since_s,
) -> float:
    """The clocks of ``leg`` entering ``new_state`` at ``t_s``, one copy for every tick of both
    robots (the Numba ticks with their state's arrays, the Python ticks with lists, through
    ``py_func``): its time in state restarts (``entered_s``); leaving SUPPORT starts its swing
    clock (``left_support_s``), landing its support clock (``support_since_s``); each (2,),
    s. Returns the time the leg stood (s) when it leaves SUPPORT (TOE_OFF), else -1."""
    entered_s[leg] = t_s
    if new_state == 1:  # TOE_OFF
        left_support_s[leg] = t_s
        return t_s - support_since_s[leg]
    if new_state == 0:  # SUPPORT
        support_since_s[leg] = t_s
    return -1.0


@numba.njit(cache=True)
def leg_state_after(
    thresholds: np.ndarray,
    state: int,
    time_in_state_s: float,
    time_since_support_s: float,
    heel_force_n: float,
    foot_force_n: float,
    ankle_ahead_of_hip_m: float,
    other_state: int,
    swing_time_s: float,
) -> int:
    """:func:`next_leg_state` for the Numba ticks of both robots, with the thresholds as
    :attr:`GaitParameters.thresholds` (7,): the one compiled copy of the state machine."""
    if state == 0:  # SUPPORT
        if (
            time_in_state_s >= thresholds[0]
            and other_state == 0
            and heel_force_n < thresholds[1]
            and ankle_ahead_of_hip_m < -thresholds[2]
        ):
            return 1
        return 0
    if state == 1:  # TOE_OFF
        if foot_force_n < thresholds[4] or time_in_state_s >= thresholds[3]:
            return 2
        return 1
    if time_since_support_s >= thresholds[5] and heel_force_n > thresholds[6]:
        return 0
    if state == 2 and time_since_support_s >= swing_time_s:  # SWING
        return 3
    return state
