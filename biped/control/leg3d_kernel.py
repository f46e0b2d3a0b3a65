"""Numba kinematics of a 3D leg of M2's structure, for the 3D Turkey Walking tick.

The leg, from the body down (``shared/design/ROBOTS.md``): hip yaw (z) and hip roll (x) at one
point ``hip_m`` beside the body origin, the hip pitch axis ``c_h`` below it, the thigh ``l1``, the
knee, the shin ``l2``, the ankle pitch axis, the ankle roll axis ``c_a`` below it, and the sole
``h_s`` below that. With the body rotation ``R_b`` and the joint angles
``(psi, phi, theta, kappa, alpha, beta)``::

    R1 = R_b Rz(psi)   R2 = R1 Rx(phi)   R3 = R2 Ry(theta)   R4 = R3 Ry(kappa)
    R5 = R4 Ry(alpha)  R6 = R5 Rx(beta)  (the foot)

Everything here is plain float arithmetic on small arrays, so one call costs a microsecond or two.
``tests/control/test_leg3d.py`` holds it to Pinocchio (the :class:`~biped.control.vmc.FrameVMC`
transform and the frame placements) at seeded configurations.

Geometry vector ``geom`` (m): ``(hip_lateral, c_h, l1, l2, c_a, h_s)``, the hip's lateral
offset without its sign.
"""

from __future__ import annotations

import math

import numba
import numpy as np

#: Rows of the joint arrays: the points of the leg, top to bottom.
P_HIP, P_PITCH, P_KNEE, P_ANKLE, P_ROLL, P_SOLE = range(6)
#: Rows of the axis array, in joint order.
A_YAW, A_ROLL, A_PITCH, A_KNEE, A_ANKLE_PITCH, A_ANKLE_ROLL = range(6)
#: Which point each joint's axis passes through.
JOINT_POINT = (P_HIP, P_HIP, P_PITCH, P_KNEE, P_ANKLE, P_ROLL)


@numba.njit(cache=True)
def quaternion_matrix(qx: float, qy: float, qz: float, qw: float, out: np.ndarray) -> None:
    """Write the rotation matrix of the unit quaternion (x, y, z, w) into ``out`` (3, 3)."""
    xx, yy, zz = qx * qx, qy * qy, qz * qz
    xy, xz, yz = qx * qy, qx * qz, qy * qz
    wx, wy, wz = qw * qx, qw * qy, qw * qz
    out[0, 0] = 1.0 - 2.0 * (yy + zz)
    out[0, 1] = 2.0 * (xy - wz)
    out[0, 2] = 2.0 * (xz + wy)
    out[1, 0] = 2.0 * (xy + wz)
    out[1, 1] = 1.0 - 2.0 * (xx + zz)
    out[1, 2] = 2.0 * (yz - wx)
    out[2, 0] = 2.0 * (xz - wy)
    out[2, 1] = 2.0 * (yz + wx)
    out[2, 2] = 1.0 - 2.0 * (xx + yy)


@numba.njit(cache=True)
def euler_zyx(R: np.ndarray) -> tuple[float, float, float]:
    """(roll, pitch, yaw) (rad) with ``R = Rz(yaw) Ry(pitch) Rx(roll)``."""
    s = -R[2, 0]
    if s > 1.0:
        s = 1.0
    elif s < -1.0:
        s = -1.0
    return math.atan2(R[2, 1], R[2, 2]), math.asin(s), math.atan2(R[1, 0], R[0, 0])


@numba.njit(cache=True)
def _rot_z(R: np.ndarray, a: float, out: np.ndarray) -> None:
    c, s = math.cos(a), math.sin(a)
    for i in range(3):
        x, y = R[i, 0], R[i, 1]
        out[i, 0] = c * x + s * y
        out[i, 1] = -s * x + c * y
        out[i, 2] = R[i, 2]


@numba.njit(cache=True)
def _rot_x(R: np.ndarray, a: float, out: np.ndarray) -> None:
    c, s = math.cos(a), math.sin(a)
    for i in range(3):
        y, z = R[i, 1], R[i, 2]
        out[i, 0] = R[i, 0]
        out[i, 1] = c * y + s * z
        out[i, 2] = -s * y + c * z


@numba.njit(cache=True)
def _rot_y(R: np.ndarray, a: float, out: np.ndarray) -> None:
    c, s = math.cos(a), math.sin(a)
    for i in range(3):
        x, z = R[i, 0], R[i, 2]
        out[i, 0] = c * x - s * z
        out[i, 1] = R[i, 1]
        out[i, 2] = s * x + c * z


@numba.njit(cache=True)
def leg_kinematics(
    base_m: np.ndarray,
    R_b: np.ndarray,
    joints_rad: np.ndarray,
    side: float,
    geom: np.ndarray,
    points_m: np.ndarray,
    axes: np.ndarray,
    R_foot: np.ndarray,
) -> None:
    """World points (6, 3), joint axes (6, 3) and the foot rotation (3, 3) of one leg.

    Parameters
    ----------
    base_m : numpy.ndarray
        (3,) world position of the body origin (m).
    R_b : numpy.ndarray
        (3, 3) body rotation.
    joints_rad : numpy.ndarray
        (6,) hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll (rad).
    side : float
        +1 for the left leg, -1 for the right.
    geom : numpy.ndarray
        (6,) the leg's lengths, see the module docstring.
    points_m, axes, R_foot : numpy.ndarray
        Outputs: rows ``P_*`` and ``A_*``.
    """
    Ra = np.empty((3, 3))
    Rb = np.empty((3, 3))
    y = side * geom[0]
    for i in range(3):
        points_m[P_HIP, i] = base_m[i] + R_b[i, 1] * y
        axes[A_YAW, i] = R_b[i, 2]
    _rot_z(R_b, joints_rad[0], Ra)  # R1
    for i in range(3):
        axes[A_ROLL, i] = Ra[i, 0]
    _rot_x(Ra, joints_rad[1], Rb)  # R2
    for i in range(3):
        points_m[P_PITCH, i] = points_m[P_HIP, i] - Rb[i, 2] * geom[1]
        axes[A_PITCH, i] = Rb[i, 1]
    _rot_y(Rb, joints_rad[2], Ra)  # R3
    for i in range(3):
        points_m[P_KNEE, i] = points_m[P_PITCH, i] - Ra[i, 2] * geom[2]
        axes[A_KNEE, i] = Ra[i, 1]
    _rot_y(Ra, joints_rad[3], Rb)  # R4
    for i in range(3):
        points_m[P_ANKLE, i] = points_m[P_KNEE, i] - Rb[i, 2] * geom[3]
        axes[A_ANKLE_PITCH, i] = Rb[i, 1]
    _rot_y(Rb, joints_rad[4], Ra)  # R5
    for i in range(3):
        points_m[P_ROLL, i] = points_m[P_ANKLE, i] - Ra[i, 2] * geom[4]
        axes[A_ANKLE_ROLL, i] = Ra[i, 0]
    _rot_x(Ra, joints_rad[5], R_foot)  # R6
    for i in range(3):
        points_m[P_SOLE, i] = points_m[P_ROLL, i] - R_foot[i, 2] * geom[5]


@numba.njit(cache=True)
def stance_rows(
    base_m: np.ndarray, points_m: np.ndarray, axes: np.ndarray, rows: np.ndarray
) -> None:
    """Write ``J_rel^T`` (6 joints x 6 wrench components) of a stance leg into ``rows``.

    Row ``i`` maps the body wrench ``W = (F, M)`` (world axes, at the body origin, the foot held)
    to joint ``i``'s torque: ``tau_i = ((p_b - p_i) x a_i) . F - a_i . M``, the transpose of the
    body's twist relative to the foot (:class:`~biped.control.vmc.FrameVMC`).
    """
    for j in range(6):
        p = JOINT_POINT[j]
        rx = base_m[0] - points_m[p, 0]
        ry = base_m[1] - points_m[p, 1]
        rz = base_m[2] - points_m[p, 2]
        ax, ay, az = axes[j, 0], axes[j, 1], axes[j, 2]
        rows[j, 0] = ry * az - rz * ay
        rows[j, 1] = rz * ax - rx * az
        rows[j, 2] = rx * ay - ry * ax
        rows[j, 3] = -ax
        rows[j, 4] = -ay
        rows[j, 5] = -az


@numba.njit(cache=True)
def swing_ik(
    target_m: np.ndarray,
    hip_m: np.ndarray,
    R_b: np.ndarray,
    yaw_joint_rad: float,
    geom: np.ndarray,
    out: np.ndarray,
) -> None:
    """Joint angles (6,) that put the ankle pitch axis at ``target_m``, the sole level.

    The hip yaw joint is given (``yaw_joint_rad``); hip roll, hip pitch and knee place the ankle
    (the knee bends the natural way; an unreachable point is pulled onto the boundary), and the
    two ankle joints turn the sole's normal to the world's vertical.

    Parameters
    ----------
    target_m, hip_m : numpy.ndarray
        (3,) world positions of the wanted ankle pitch point and of the hip point (m).
    R_b : numpy.ndarray
        (3, 3) body rotation.
    """
    R1 = np.empty((3, 3))
    _rot_z(R_b, yaw_joint_rad, R1)
    d0 = target_m[0] - hip_m[0]
    d1 = target_m[1] - hip_m[1]
    d2 = target_m[2] - hip_m[2]
    dx = R1[0, 0] * d0 + R1[1, 0] * d1 + R1[2, 0] * d2
    dy = R1[0, 1] * d0 + R1[1, 1] * d1 + R1[2, 1] * d2
    dz = R1[0, 2] * d0 + R1[1, 2] * d1 + R1[2, 2] * d2
    # d = Rx(phi) (ux, 0, uz) with uz < 0: phi from the y-z plane, then a planar two-link leg.
    phi = math.atan2(dy, -dz)
    rho = math.sqrt(dy * dy + dz * dz)
    x = dx
    z = -(rho - geom[1])
    l1, l2 = geom[2], geom[3]
    cos_k = (x * x + z * z - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    if cos_k > 1.0:
        cos_k = 1.0
    elif cos_k < -1.0:
        cos_k = -1.0
    knee = math.acos(cos_k)
    gamma = math.atan2(-x, -z)
    theta = gamma - math.atan2(l2 * math.sin(knee), l1 + l2 * math.cos(knee))
    # World up seen in the frame after the hip roll: n = (R1 Rx(phi))^T e_z.
    c, s = math.cos(phi), math.sin(phi)
    nx = R1[2, 0]
    ny = c * R1[2, 1] + s * R1[2, 2]
    nz = -s * R1[2, 1] + c * R1[2, 2]
    # Ry(sigma) Rx(beta) e_z = n, with sigma = theta + kappa + alpha.
    if ny > 1.0:
        ny = 1.0
    elif ny < -1.0:
        ny = -1.0
    beta = -math.asin(ny)
    sigma = math.atan2(nx, nz)
    out[0] = yaw_joint_rad
    out[1] = phi
    out[2] = theta
    out[3] = knee
    out[4] = sigma - theta - knee
    out[5] = beta
