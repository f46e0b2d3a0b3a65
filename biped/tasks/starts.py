"""Start states of learning trials: the seed's fixed start and six start postures.

A posture is where each ankle stands relative to the hip (m, forward positive), both feet flat
on z = 0, the body upright at the controller's hip height. The leg further behind swings first.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from biped.control.planar_leg import two_link_ik
from biped.robots.robot import Robot
from biped.robots.specs import SpringFlamingoSpec
from biped.tasks.observation import Observation
from biped.tasks.walking import start_state
from biped.tasks.walking3d import start_state_3d

#: (left, right) ankle ahead of the hip (m) of the six start postures; the first is the fixed
#: start (legs parallel). Relative to the legs' length 0.84 m of Spring Flamingo; scaled with it.
#: The robot is symmetric and the leg behind swings first, so a posture and its mirror image
#: (left and right swapped) are one trial: the six are distinct as (stance ankle ahead of the
#: hip, step length) pairs, with step lengths 0, 0.1, 0.2 and 0.3 m.
START_POSTURES_M = (
    (0.0, 0.0),
    (0.10, -0.10),
    (0.15, -0.05),
    (0.05, -0.15),
    (0.20, -0.10),
    (0.05, -0.05),
)

_REFERENCE_LEG_M = SpringFlamingoSpec().thigh_length_m + SpringFlamingoSpec().shin_length_m


@dataclass(frozen=True)
class Start:
    """One trial's start.

    Attributes
    ----------
    q, v : numpy.ndarray
        Configuration and velocity.
    first_swing : str
        "left" or "right": the leg further behind.
    posture : int
        Index into :data:`START_POSTURES_M`.
    speed_mps : float
        Initial forward speed (m/s).
    left_ahead_of_hip_m, right_ahead_of_hip_m : float
        Where the ankles stand relative to the hip (m).
    sway_mps : float
        A 3D start's lateral speed towards its first stance foot (m/s); 0 for a planar one.
    """

    q: np.ndarray
    v: np.ndarray
    first_swing: str
    posture: int
    speed_mps: float
    left_ahead_of_hip_m: float
    right_ahead_of_hip_m: float
    sway_mps: float = 0.0

    def observation(self) -> Observation:
        """The learner's state before the first swing: the stance leg is the one ahead."""
        stance, swing = self.left_ahead_of_hip_m, self.right_ahead_of_hip_m
        if self.first_swing == "left":
            stance, swing = swing, stance
        return Observation(self.speed_mps, stance, stance - swing)


def posture_start(robot: Robot, posture: int, speed_mps: float, hip_height_m: float) -> Start:
    """The start in posture ``posture`` at ``speed_mps``, the hip ``hip_height_m`` high."""
    if not 0 <= posture < len(START_POSTURES_M):
        raise ValueError(f"posture must be in 0..{len(START_POSTURES_M) - 1}, got {posture}")
    spec = robot.spec
    scale = (spec.thigh_length_m + spec.shin_length_m) / _REFERENCE_LEG_M
    left_m, right_m = (scale * x for x in START_POSTURES_M[posture])
    q, v = start_state(robot, speed_mps, hip_height_m)
    reach = hip_height_m - spec.sole_below_ankle_m
    for side, x in (("left", left_m), ("right", right_m)):
        hip, knee, ankle = two_link_ik(x, -reach, 0.0, spec.thigh_length_m, spec.shin_length_m)
        q[robot.joint_q_index(f"{side}_hip")] = hip
        q[robot.joint_q_index(f"{side}_knee")] = knee
        q[robot.joint_q_index(f"{side}_ankle")] = ankle
    first = "left" if left_m < right_m else "right"
    return Start(q, v, first, posture, float(speed_mps), left_m, right_m)


def random_posture_start(
    robot: Robot,
    rng: np.random.Generator,
    speed_range_mps: tuple[float, float],
    hip_height_m: float,
) -> Start:
    """One of the six postures and a uniform speed in ``speed_range_mps``, drawn from ``rng``."""
    posture = int(rng.integers(len(START_POSTURES_M)))
    speed = float(rng.uniform(*speed_range_mps))
    return posture_start(robot, posture, speed, hip_height_m)


def start_3d(
    robot: Robot, speed_mps: float, sway_mps: float, first_stance: str, hip_height_m: float
) -> Start:
    """A 3D robot's start: legs parallel under the hips
    (:func:`~biped.tasks.walking3d.start_state_3d`), ``speed_mps`` forward and ``sway_mps``
    towards ``first_stance``; the other leg swings first."""
    q, v = start_state_3d(robot, speed_mps, hip_height_m, sway_mps, first_stance)
    first = "right" if first_stance == "left" else "left"
    return Start(q, v, first, 0, float(speed_mps), 0.0, 0.0, float(sway_mps))


def random_start_3d(
    robot: Robot,
    rng: np.random.Generator,
    speed_range_mps: tuple[float, float],
    sway_range_mps: tuple[float, float],
    hip_height_m: float,
) -> Start:
    """A 3D start drawn from ``rng``: the first stance foot (left or right), then a uniform
    forward speed, then a uniform sway towards that foot."""
    first_stance = ("left", "right")[int(rng.integers(2))]
    speed = float(rng.uniform(*speed_range_mps))
    sway = float(rng.uniform(*sway_range_mps))
    return start_3d(robot, speed, sway, first_stance, hip_height_m)
