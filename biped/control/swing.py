"""The swing leg: a fixed-shape trajectory of the ankle in hip-relative coordinates.

Only two numbers vary from step to step, so that learning them is well posed: the horizontal end
position of the ankle relative to the hip, and the swing time ``T``. In the phase ``s = t / T``
the ankle moves from where it left the ground to the end point along a minimum-jerk profile
``m(s) = 10 s^3 - 15 s^4 + 6 s^5`` (zero velocity and acceleration at both ends), and a clearance
bump ``c 16 s^2 (1 - s)^2`` lifts it off the ground in between. After the phase the leg holds the
end position and reaches down at a constant rate until touchdown. Joint targets come from the
two-link inverse kinematics with the foot level; a joint PD tracks them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba

from biped.control.planar_leg import two_link_ik
from biped.validation import check_non_negative_fields


@dataclass(frozen=True)
class SwingGains:
    """Joint PD gains of the swing leg and the shape of its trajectory.

    The foot is light (0.35 kg, 0.0026 kg m^2 about the ankle): with the 1 ms zero-order-hold
    control period the ankle damping must keep ``kd T / I`` well below 2.

    Attributes
    ----------
    hip_kp_nm_per_rad, hip_kd_nms_per_rad : float
        Hip PD.
    knee_kp_nm_per_rad, knee_kd_nms_per_rad : float
        Knee PD.
    ankle_kp_nm_per_rad, ankle_kd_nms_per_rad : float
        Ankle PD (keeps the foot level).
    clearance_m : float
        Height of the clearance bump at mid-swing (m).
    end_below_sole_m : float
        The trajectory ends this far below the standing sole height, so the foot reaches for
        the ground (m).
    extend_rate_mps : float
        After the phase, the ankle target descends at this rate until touchdown (m/s).
    """

    hip_kp_nm_per_rad: float = 300.0
    hip_kd_nms_per_rad: float = 12.0
    knee_kp_nm_per_rad: float = 150.0
    knee_kd_nms_per_rad: float = 4.0
    ankle_kp_nm_per_rad: float = 10.0
    ankle_kd_nms_per_rad: float = 0.3
    clearance_m: float = 0.06
    end_below_sole_m: float = 0.01
    extend_rate_mps: float = 0.3

    def __post_init__(self) -> None:
        check_non_negative_fields(self)


@numba.njit(cache=True)
def minimum_jerk(s: float) -> float:
    """``10 s^3 - 15 s^4 + 6 s^5`` on [0, 1], clamped outside."""
    if s <= 0.0:
        return 0.0
    if s >= 1.0:
        return 1.0
    return s * s * s * (10.0 + s * (-15.0 + 6.0 * s))


@numba.njit(cache=True)
def clearance_bump(s: float) -> float:
    """``16 s^2 (1 - s)^2``: 0 at both ends, 1 at mid-swing; 0 outside [0, 1]."""
    if s <= 0.0 or s >= 1.0:
        return 0.0
    return 16.0 * s * s * (1.0 - s) * (1.0 - s)


@numba.njit(cache=True)
def swing_end_height_m(
    hip_height_m: float, ankle_above_sole_m: float, end_below_sole_m: float
) -> float:
    """Where the swing's ankle trajectory ends, above the hip (m, negative): the ankle as high
    above the ground as it stands (``hip_height_m`` the set point of the hip above the sole,
    ``ankle_above_sole_m`` the ankle's height above its sole), and ``end_below_sole_m`` lower,
    so that the foot reaches for the ground. One copy for both robots' ticks."""
    return -(hip_height_m - ankle_above_sole_m) - end_below_sole_m


@numba.njit(cache=True)
def ankle_target(
    t_s: float,
    swing_time_s: float,
    start_x_m: float,
    start_z_m: float,
    end_x_m: float,
    end_z_m: float,
    clearance_m: float,
    extend_rate_mps: float,
) -> tuple[float, float]:
    """Ankle position relative to the hip (m) at time ``t_s`` since the swing began."""
    s = t_s / swing_time_s
    m = minimum_jerk(s)
    x = start_x_m + (end_x_m - start_x_m) * m
    z = start_z_m + (end_z_m - start_z_m) * m + clearance_m * clearance_bump(s)
    if s > 1.0:
        z -= extend_rate_mps * (t_s - swing_time_s)
    return x, z


def joint_targets(
    t_s: float,
    dt_s: float,
    swing_time_s: float,
    start_x_m: float,
    start_z_m: float,
    end_x_m: float,
    end_z_m: float,
    pitch_rad: float,
    pitch_rate_radps: float,
    gains: SwingGains,
    thigh_length_m: float,
    shin_length_m: float,
) -> tuple[float, float, float, float, float, float]:
    """Desired (hip, knee, ankle) angles (rad) and rates (rad/s) of the swing leg.

    Rates are the forward difference of the inverse kinematics over ``dt_s``, which also carries
    the body's pitch rate (the targets are relative to the moving body).
    """
    x0, z0 = ankle_target(
        t_s,
        swing_time_s,
        start_x_m,
        start_z_m,
        end_x_m,
        end_z_m,
        gains.clearance_m,
        gains.extend_rate_mps,
    )
    x1, z1 = ankle_target(
        t_s + dt_s,
        swing_time_s,
        start_x_m,
        start_z_m,
        end_x_m,
        end_z_m,
        gains.clearance_m,
        gains.extend_rate_mps,
    )
    h0, k0, a0 = two_link_ik(x0, z0, pitch_rad, thigh_length_m, shin_length_m)
    h1, k1, a1 = two_link_ik(
        x1, z1, pitch_rad + pitch_rate_radps * dt_s, thigh_length_m, shin_length_m
    )
    inv = 1.0 / dt_s
    return h0, k0, a0, (h1 - h0) * inv, (k1 - k0) * inv, (a1 - a0) * inv
