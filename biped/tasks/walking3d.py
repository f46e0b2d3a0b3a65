"""What closed-loop walking needs of a 3D robot: the start, the fall check, the frontal measures.

:func:`biped.tasks.walking.walk` uses these when the robot is not planar: the standard start
(legs parallel under the hips, feet flat, a forward speed and a sway towards the first stance
foot), falls (hip too low, body tipped over, a knee or the trunk on the ground), and the measures
of a 3D walk (lateral drift, heading change, roll and pitch RMS).
"""

from __future__ import annotations

import math

import numpy as np

from biped.control.spatial_leg import SpatialLeg, base_rpy
from biped.dynamics.terrain import Terrain
from biped.robots.robot import Robot

#: Body origin above the soles at the standard 3D start (m): the controller's set point.
START_HIP_HEIGHT_3D_M = 0.92
#: Lateral speed of the standard 3D start towards the first stance foot (m/s): about the
#: sway of the linear inverted pendulum's periodic gait at touchdown, ``b w tanh(w T / 2)``.
START_SWAY_MPS = 0.15
#: A body tipped further than this in roll or pitch has fallen (rad).
MAX_TILT_RAD = 0.8


def start_state_3d(
    robot: Robot,
    speed_mps: float,
    hip_height_m: float = START_HIP_HEIGHT_3D_M,
    sway_mps: float = START_SWAY_MPS,
    first_stance: str = "left",
) -> tuple[np.ndarray, np.ndarray]:
    """Legs parallel under the hips, feet flat on z = 0, body upright, moving forward.

    ``sway_mps`` moves the body towards ``first_stance`` (the foot that supports while the other
    takes the first swing).
    """
    if robot.planar:
        raise ValueError(f"start_state_3d is for 3D robots; {robot.name!r} is planar")
    if first_stance not in ("left", "right"):
        raise ValueError(f"first_stance must be 'left' or 'right', got {first_stance!r}")
    spec = robot.spec
    ankle_above_sole = spec.ankle_roll_below_pitch_m + spec.sole_below_ankle_m
    reach = hip_height_m - ankle_above_sole - spec.hip_pitch_below_roll_m
    if not 0.3 < reach < spec.thigh_length_m + spec.shin_length_m:
        raise ValueError(f"hip_height_m = {hip_height_m} m is out of the legs' reach")
    q = robot.neutral_configuration()
    q[2] = hip_height_m
    # The hip point is at the body origin's height; the ankle point the sole's depth above z = 0.
    ankle_in_hip = np.array([0.0, 0.0, spec.sole_below_ankle_m - hip_height_m])
    for side in ("left", "right"):
        leg = SpatialLeg(robot, side)
        q[leg.q_index] = leg.swing_ik(ankle_in_hip, np.zeros(3))
    v = np.zeros(robot.nv)
    v[0] = speed_mps
    v[1] = sway_mps if first_stance == "left" else -sway_mps
    return q, v


def body_angles(q: np.ndarray) -> tuple[float, float, float]:
    """(roll, pitch, yaw) of the free-flyer base (rad)."""
    return base_rpy(q, 3)


class FallCheck3D:
    """Hip height and body tilt (knees and trunk are the simulator's body points); collects the
    roll and pitch of every check for their RMS.

    Parameters
    ----------
    terrain : Terrain
        The ground under the robot.
    min_hip_height_m : float
        A fall: the body origin lower than this above the ground (m).
    """

    def __init__(self, terrain: Terrain, min_hip_height_m: float) -> None:
        self.terrain = terrain
        self.min_hip_height_m = min_hip_height_m
        self.n = 0
        self.roll_sq = 0.0
        self.pitch_sq = 0.0

    def __call__(self, q: np.ndarray) -> str:
        roll, pitch, _ = body_angles(q)
        self.n += 1
        self.roll_sq += roll * roll
        self.pitch_sq += pitch * pitch
        height = float(q[2]) - self.terrain.height_m(float(q[0]))
        if height < self.min_hip_height_m:
            return f"hip height {height:.3f} m below {self.min_hip_height_m} m"
        if abs(roll) > MAX_TILT_RAD or abs(pitch) > MAX_TILT_RAD:
            return f"body tipped over (roll {roll:.2f} rad, pitch {pitch:.2f} rad)"
        return ""

    def rms_rad(self) -> tuple[float, float]:
        """RMS of the body roll and pitch over the checks (rad)."""
        if self.n == 0:
            return 0.0, 0.0
        return math.sqrt(self.roll_sq / self.n), math.sqrt(self.pitch_sq / self.n)


def frontal_measures(q0: np.ndarray, q1: np.ndarray, check: FallCheck3D) -> dict:
    """``lateral_drift_m`` (|y| at the end), ``heading_change_rad``, ``roll_rms_rad``,
    ``pitch_rms_rad`` of a walk from ``q0`` to ``q1``."""
    yaw0 = body_angles(q0)[2]
    yaw1 = body_angles(q1)[2]
    change = (yaw1 - yaw0 + math.pi) % (2.0 * math.pi) - math.pi
    roll_rms, pitch_rms = check.rms_rad()
    return {
        "lateral_drift_m": abs(float(q1[1])),
        "heading_change_rad": change,
        "roll_rms_rad": roll_rms,
        "pitch_rms_rad": pitch_rms,
    }
