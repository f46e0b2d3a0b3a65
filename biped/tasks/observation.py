"""What the learner sees at a touchdown, and the reward it gets for the step that led there.

The state (the seed's three numbers, in this order, SI units):

=====  ================================  ===========================================  ======
index  name                              what                                         unit
=====  ================================  ===========================================  ======
0      ``hip_speed_mps``                 horizontal hip velocity just after landing   m/s
1      ``landed_ankle_ahead_of_hip_m``   landed ankle ahead of the hip, d_ha_x+       m
2      ``step_length_m``                 landed ankle ahead of the other ankle        m
=====  ================================  ===========================================  ======

The reward is the seed's: 0 while the walk goes on (which means -0.1 < v_x < 1.3 m/s and nothing
but a foot on the ground), -1 on a failure. It is returned with its named terms, one per kind of
failure, which sum to it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biped.control.placement import TouchdownState

#: Names of the state's components, in the order of :func:`state_vector`.
STATE_NAMES = ("hip_speed_mps", "landed_ankle_ahead_of_hip_m", "step_length_m")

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
    """

    hip_speed_mps: float
    landed_ankle_ahead_of_hip_m: float
    step_length_m: float

    @classmethod
    def from_touchdown(cls, td: TouchdownState) -> Observation:
        """The state of a touchdown the controller reports."""
        return cls(td.hip_speed_mps, td.landed_ankle_ahead_of_hip_m, td.step_length_m)

    def vector(self) -> np.ndarray:
        """Shape (3,), components in :data:`STATE_NAMES` order."""
        return np.array([self.hip_speed_mps, self.landed_ankle_ahead_of_hip_m, self.step_length_m])


def reward(failure_kind: str | None) -> tuple[float, dict[str, float]]:
    """The reward of one step and its named terms.

    Parameters
    ----------
    failure_kind : str or None
        None if the step ended in a touchdown with the walk going on; otherwise one of
        :data:`FAILURE_KINDS`.

    Returns
    -------
    reward : float
        0 or -1.
    terms : dict
        One entry per failure kind; they sum to ``reward``.
    """
    if failure_kind is not None and failure_kind not in FAILURE_KINDS:
        raise ValueError(
            f"failure_kind must be None or one of {FAILURE_KINDS}, got {failure_kind!r}"
        )
    terms = {kind: FAILURE_REWARD if kind == failure_kind else 0.0 for kind in FAILURE_KINDS}
    return sum(terms.values()), terms
