"""What the learner sees at a touchdown, and the reward it gets for the step that led there.

The state (the seed's three numbers, in this order, SI units):

=====  ================================  ===========================================  ======
index  name                              what                                         unit
=====  ================================  ===========================================  ======
0      ``hip_speed_mps``                 horizontal hip velocity just after landing   m/s
1      ``landed_ankle_ahead_of_hip_m``   landed ankle ahead of the hip, d_ha_x+       m
2      ``step_length_m``                 landed ankle ahead of the other ankle        m
=====  ================================  ===========================================  ======

With speed commands (``TWRLConfig.speed_command_mps``) the state has a fourth component:

=====  ================================  ===========================================  ======
3      ``desired_speed_mps``             the speed commanded at the touchdown         m/s
=====  ================================  ===========================================  ======

With the terrain knowledge ``"local-slope"`` (``TWRLConfig.terrain_knowledge``) the state has
one more component, last (index 3, or 4 with speed commands):

=====  ================================  ===========================================  ======
3/4    ``ground_slope_rad``              slope of the ground under the landed ankle   rad
=====  ================================  ===========================================  ======

What the robot knows of the terrain is an explicit option (:data:`TERRAIN_KNOWLEDGE`):
``"none"`` (the default, the seed's), ``"local-slope"``, the slope under the foot that has
just landed, positive uphill (the ground the next stance rolls over), or ``"next-step"``, in the
same component the grade of the ground from the landed ankle to 0.3 m ahead,
``atan((h(x + 0.3) - h(x)) / 0.3)`` (the next step's rise over its run: a stair's riser shows
here, where the slope under the foot is a tread's 0; :func:`biped.tasks.twrl.known_ground_rad`).

With ``"next-riser"`` the state has two ground components instead, last (indices 3 and 4, or 4
and 5 with speed commands), what the grade lumps together told apart
(:func:`biped.tasks.twrl.known_riser`):

=====  ================================  ===========================================  ======
3/4    ``next_rise_m``                   rise of the first riser ahead of the landed  m
                                         ankle (negative down), 0 if none within
                                         0.5 m
4/5    ``next_riser_ahead_m``            how far ahead of the landed ankle that       m
                                         riser starts, 0.5 m if none
=====  ================================  ===========================================  ======

The grade over 0.3 m is 0 both on flat ground and on a tread longer than 0.3 m whose riser
lies beyond 0.3 m, and it mixes the rise with the riser's distance; these two components do not.

The reward is the seed's: 0 while the walk goes on (which means -0.1 < v_x < 1.3 m/s and nothing
but a foot on the ground), -1 on a failure. It is returned with its named terms, one per kind of
failure, which sum to it. Its variant ``"speed"`` (``TWRLConfig.reward``) adds the named term
``speed_error``: ``-w |v_step - v_d|`` for each step that ends in a touchdown, ``v_step`` the
hip's mean speed over the step, ``v_d`` the command, ``w`` the config's
``speed_error_weight_per_mps``; a failure's reward is the seed's -1 alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from biped.control.placement import TouchdownState

#: Names of the state's components, in the order of :meth:`Observation.vector`.
STATE_NAMES = ("hip_speed_mps", "landed_ankle_ahead_of_hip_m", "step_length_m")
#: The name of the fourth component, with speed commands.
COMMAND_STATE_NAME = "desired_speed_mps"
#: The name of the last component, with the terrain knowledge "local-slope".
SLOPE_STATE_NAME = "ground_slope_rad"
#: The names of the two ground components with the terrain knowledge "next-riser".
RISER_STATE_NAMES = ("next_rise_m", "next_riser_ahead_m")
#: What the robot may know of the terrain: nothing, the slope under the landed foot, the
#: grade of the next step, or the next riser's rise and distance.
TERRAIN_KNOWLEDGE = ("none", "local-slope", "next-step", "next-riser")
#: The rewards a run may learn from: the seed's 0 / -1, or with the speed-error term.
REWARDS = ("seed", "speed")

#: Kinds of failure, each a term of the reward.
FAILURE_KINDS = ("speed", "fall", "body_contact", "stall")

#: The reward of a failed step (and of a fall).
FAILURE_REWARD = -1.0


@dataclass(frozen=True)
class Observation:
    """The learner's state at a touchdown (see the module's table).

    Attributes
    ----------
    hip_speed_mps : float
        v_hip_x+ (m/s).
    landed_ankle_ahead_of_hip_m : float
        d_ha_x+ (m).
    step_length_m : float
        d_step+ (m).
    desired_speed_mps : float or None
        The commanded speed (m/s) when the learner sees it (speed commands); None otherwise.
    ground_slope_rad : float or None
        The slope under the landed ankle (rad, positive uphill) when the learner knows it
        (terrain knowledge ``"local-slope"``); None otherwise.
    next_riser : tuple of float or None
        (``next_rise_m``, ``next_riser_ahead_m``) with the terrain knowledge ``"next-riser"``
        (m); None otherwise.
    """

    hip_speed_mps: float
    landed_ankle_ahead_of_hip_m: float
    step_length_m: float
    desired_speed_mps: float | None = None
    ground_slope_rad: float | None = None
    next_riser: tuple[float, float] | None = None

    @classmethod
    def from_touchdown(
        cls,
        td: TouchdownState,
        speed_command: bool = False,
        ground_slope: bool = False,
        next_riser: bool = False,
    ) -> Observation:
        """The state of a touchdown the controller reports (with its command, the slope
        under the landed ankle and the next riser, each if asked)."""
        command = td.desired_speed_mps if speed_command else None
        slope = td.ground_slope_rad if ground_slope else None
        riser = (td.next_rise_m, td.next_riser_ahead_m) if next_riser else None
        return cls(
            td.hip_speed_mps, td.landed_ankle_ahead_of_hip_m, td.step_length_m, command, slope,
            riser,
        )  # fmt: skip

    def vector(self) -> np.ndarray:
        """Shape (3,), components in :data:`STATE_NAMES` order; then the command, the
        ground slope and the next riser's two numbers, each when present."""
        values = [self.hip_speed_mps, self.landed_ankle_ahead_of_hip_m, self.step_length_m]
        if self.desired_speed_mps is not None:
            values.append(self.desired_speed_mps)
        if self.ground_slope_rad is not None:
            values.append(self.ground_slope_rad)
        if self.next_riser is not None:
            values.extend(self.next_riser)
        return np.array(values)


def reward(
    failure_kind: str | None,
    speed_error_mps: float | None = None,
    speed_error_weight_per_mps: float = 1.0,
) -> tuple[float, dict[str, float]]:
    """The reward of one step and its named terms.

    Parameters
    ----------
    failure_kind : str or None
        None if the step ended in a touchdown with the walk going on; otherwise one of
        :data:`FAILURE_KINDS`.
    speed_error_mps : float, optional
        For the ``"speed"`` reward: the step's mean hip speed minus the command (m/s). None
        (the seed's reward): no speed term.
    speed_error_weight_per_mps : float
        ``w`` of the speed term (reward per m/s of error), >= 0.

    Returns
    -------
    reward : float
        0 or -1 (the seed's); minus ``w |speed_error_mps|`` with the speed term.
    terms : dict
        One entry per failure kind, and ``speed_error`` when it is given; they sum to
        ``reward``.
    """
    if failure_kind is not None and failure_kind not in FAILURE_KINDS:
        raise ValueError(
            f"failure_kind must be None or one of {FAILURE_KINDS}, got {failure_kind!r}"
        )
    terms = {kind: FAILURE_REWARD if kind == failure_kind else 0.0 for kind in FAILURE_KINDS}
    if speed_error_mps is not None:
        if not (math.isfinite(speed_error_weight_per_mps) and speed_error_weight_per_mps >= 0.0):
            raise ValueError(
                f"speed_error_weight_per_mps must be >= 0, got {speed_error_weight_per_mps!r}"
            )
        terms["speed_error"] = -speed_error_weight_per_mps * abs(float(speed_error_mps))
    return sum(terms.values()), terms
