"""The frontal plane as a learning problem: what the lateral agent sees, and what it chooses.

A 3D robot decides, at each touchdown, where the next swing foot ends laterally. The robot is
left-right symmetric, so the frontal state and action are expressed in the frame of the leg that
swings next: "outward" is towards that leg's side (+y for a left swing, -y for a right one).
One agent then serves both legs, and a state seen before a left swing teaches the mirror state
before a right one.

=====  ===================================  =======================================  ======
index  name                                 what                                     unit
=====  ===================================  =======================================  ======
0      ``lateral_speed_outward_mps``        lateral hip velocity just after landing,  m/s
                                            v_hip_y+, towards the swing side
1      ``landed_ankle_outward_of_hip_m``    the landed ankle's lateral offset from    m
                                            the hip, d_ha_y+, towards the swing side
                                            (negative: the stance foot is on the
                                            other side)
2      ``body_roll_outward_rad``            body roll, the swing side's hip up        rad
                                            (``TWRLConfig.frontal_roll_state`` only)
=====  ===================================  =======================================  ======

The action is the swing ankle's lateral end position outward of the body origin (the middle of
the hip line), one of ``TWRLConfig.lateral_range_m``; in the world's frame it is
``side * outward`` (``SwingParameters.end_left_of_hip_m``).

Why the body roll is left out by default: the roll spring-damper holds it near zero (its RMS is
0.01 to 0.02 rad in M2's walks), so at a touchdown it moves the centre of mass sideways by about
``0.13 m * 0.015 = 2 mm``, against a lateral ankle offset of 0.1 m and a sway of 0.1 to 0.3 m/s
that move it by 3 to 10 cm over a stance; a third dimension would cost the CMAC's generalisation
more than it tells. It is an option for the cases where roll is large (pushes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from biped.control.placement import SwingParameters, TouchdownState
from biped.tasks.actions import grid

#: Names of the frontal state's components (the roll only with ``frontal_roll_state``).
FRONTAL_STATE_NAMES = (
    "lateral_speed_outward_mps",
    "landed_ankle_outward_of_hip_m",
    "body_roll_outward_rad",
)
#: The roll component's state box is +- this (rad).
FRONTAL_ROLL_MAX_RAD = 0.3
#: The roll component's CMAC tile width (rad), table cells and GRBF centres.
FRONTAL_ROLL_TILE_RAD = 0.3
FRONTAL_ROLL_CELLS = 2
FRONTAL_ROLL_CENTRES = 3


def swing_side(state: TouchdownState) -> float:
    """+1 when the left leg swings next, -1 for the right."""
    return 1.0 if state.swing_hip_left_of_hip_m >= 0.0 else -1.0


def frontal_vector(state: TouchdownState, roll: bool = False) -> np.ndarray:
    """The frontal state of ``state`` (see the module's table), shape (2,) or (3,) with roll.

    The body roll about +x lifts the left side for positive roll; towards the swing side it is
    ``side * roll``.
    """
    side = swing_side(state)
    values = [side * state.hip_lateral_speed_mps, side * state.landed_ankle_left_of_hip_m]
    if roll:
        values.append(side * state.body_roll_rad)
    return np.array(values)


@dataclass(frozen=True)
class LateralActions:
    """The lateral end positions the frontal agent may choose.

    Attributes
    ----------
    outward_m : tuple of float
        Swing ankle end positions outward of the body origin (m).
    swing_time_s : float
        The swing time the frontal agent's swings carry (s); a sagittal policy sets the one
        that is used.
    """

    outward_m: tuple[float, ...]
    swing_time_s: float

    def __post_init__(self) -> None:
        if not self.outward_m:
            raise ValueError("LateralActions needs at least one lateral end position")
        if not all(math.isfinite(y) for y in self.outward_m):
            raise ValueError(f"LateralActions.outward_m must be finite, got {self.outward_m!r}")

    @property
    def n_actions(self) -> int:
        """The number of actions."""
        return len(self.outward_m)

    def end_left_of_hip_m(self, action: int, state: TouchdownState) -> float:
        """The world-frame lateral end (m, + left) of action ``action`` for the next swing."""
        return swing_side(state) * self.outward_m[int(action)]

    def swing(self, action: int, state: TouchdownState) -> SwingParameters:
        """The swing of action ``action`` (only its lateral end is the frontal agent's)."""
        return SwingParameters(0.0, self.swing_time_s, self.end_left_of_hip_m(action, state))


class ConstantLateralAction:
    """A frontal agent that takes action ``action`` of ``actions`` at every touchdown, as a
    learned frontal agent's action becomes a swing (:meth:`LateralActions.swing`): a constant
    lateral end outward of the body, or (``TWRLConfig.lateral_action_base``) a constant
    outward correction of the rule it is added to.

    Parameters
    ----------
    actions : LateralActions
        The frontal actions.
    action : int
        The index held.
    """

    def __init__(self, actions: LateralActions, action: int) -> None:
        if isinstance(action, bool) or not 0 <= int(action) < actions.n_actions:
            raise ValueError(
                f"ConstantLateralAction.action must be in 0..{actions.n_actions - 1}, got "
                f"{action!r}"
            )
        self.actions = actions
        self.action = int(action)

    def choose(self, state: TouchdownState) -> SwingParameters:
        """The action's swing at this touchdown (only its lateral end is the agent's)."""
        return self.actions.swing(self.action, state)


def lateral_actions(
    lateral_range_m: tuple[float, float, float], swing_time_s: float
) -> LateralActions:
    """The frontal actions of ``TWRLConfig.lateral_range_m``."""
    return LateralActions(grid("TWRLConfig.lateral_range_m", *lateral_range_m), swing_time_s)


@dataclass(frozen=True)
class OutwardLateral:
    """A constant lateral end position: ``outward_m`` outward of the body origin, every step
    (the frontal constant baseline; M2's hips are 0.092 m out).

    Attributes
    ----------
    outward_m : float
        Outward of the body origin towards the swing side (m).
    """

    outward_m: float

    def end_left_of_hip_m(self, state: TouchdownState) -> float:
        """``side * outward_m``."""
        return swing_side(state) * self.outward_m
