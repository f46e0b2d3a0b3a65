"""The 3D six-joint leg: stance VMC transform, hip-to-ankle kinematics, swing IK, CoP bounds.

The spatial twin of :mod:`biped.control.planar_leg`, for M2 and any biped of its structure: per
leg, from the body to the foot, hip yaw (z), hip roll (x), hip pitch (y), knee (y), ankle pitch
(y), ankle roll (x). :class:`SpatialLeg` reads the geometry of one leg (the joint placements) from
the robot's Pinocchio model once, and evaluates it with small Numba kernels; the tests hold the
kernels to :class:`~biped.control.vmc.FrameVMC` and to Pinocchio's forward kinematics.

Points and frames
-----------------
- The wrench point P: the origin of the ``body`` frame (the free-flyer base, the middle of the
  hip line on M2). Forces and moments are in world-aligned axes, the moment about P.
- The hip point H: the origin of the hip yaw joint, where the hip yaw and hip roll axes meet.
- The ankle point A: the origin of the ankle roll joint, which is also the origin of the foot
  frame (``left_foot``); the sole lies ``sole_below_ankle_m`` below it along the foot's z axis.

The stance transform
--------------------
With the foot held still, joint ``j`` (unit axis ``a_j`` through the point ``p_j``, both in world
axes) turns everything above it, the body included, about its axis. The body's twist relative to
the foot, per unit joint rate, taken at P, is therefore::

    J_rel[:, j] = ( -(a_j x (P - p_j)),  -a_j )  =  ( (P - p_j) x a_j,  -a_j )

(the foot's Jacobian column is ``(a_j x (P - p_j), a_j)``; seen from the foot, the body turns the
other way). By virtual work, ``tau . qdot = W . (J_rel qdot)`` for all ``qdot``, so

    tau_j = J_rel[:, j] . W = -a_j . (M + (P - p_j) x F)

Read it: each joint carries minus the wrench's moment about its own axis. The hip yaw joint, at
the top, carries only ``-a_1 . (M + (P - H) x F)``; the ankle roll, at the bottom, the moment of
the whole wrench about the ankle's roll axis. For the planar leg this reduces to
``tau_h = -M_y`` and the rows of :func:`biped.control.planar_leg.stance_torques`.

The swing leg's inverse kinematics
----------------------------------
Given the ankle point's target ``d`` relative to the hip point (world axes), the body's rotation
and the hip yaw angle, find hip roll, hip pitch, knee, ankle pitch, ankle roll with the sole
level. In the hip yaw frame (rotation ``R_y = R_body Rz(yaw)``) the target is ``r = R_y^T d``
and the world's up direction ``n = R_y^T e_z``. Everything below the hip roll joint lies in one
plane (the leg's plane, normal to the pitch axes), and so does the ankle link: with the sole
level, the ankle link points along ``n`` projected on that plane. So the plane contains ``r``::

    hip roll        = atan2(r_y, -r_z)
    m               = Rx(-roll) n = Ry(beta) Rx(ankle_roll) e_z
    beta            = atan2(m_x, m_z)               the foot's pitch in the leg's plane
    ankle roll      = atan2(-m_y, sqrt(m_x^2 + m_z^2))

and the ankle pitch axis, ``a0`` up the ankle link, is the end of a planar two-link leg hanging
from the hip pitch axis (``h0`` below the roll axis), solved as in ``planar_leg.two_link_ik``;
the ankle pitch angle closes ``hip pitch + knee + ankle pitch = beta``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple

import numba
import numpy as np

from biped.robots.robot import Robot

#: The leg's joints, body to foot, and the axis (0 x, 1 y, 2 z) each turns about.
LEG_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
LEG_AXES = (2, 0, 1, 1, 1, 0)
_SHORTNAME_AXIS = {"JointModelRX": 0, "JointModelRY": 1, "JointModelRZ": 2}
#: Placements read from a model are taken as exact when they differ from the closed form's
#: assumptions (identity rotations, offsets along -z) by less than this.
_GEOMETRY_TOL = 1e-12
#: A swing target this close to the workspace's boundary (m) counts as reached.
_REACH_TOL = 1e-12


@numba.njit(cache=True)
def _base_rotation(q: np.ndarray, quat_index: int) -> tuple:
    """The free flyer's rotation (row-major 9-tuple) from its unit quaternion (x, y, z, w)."""
    x = q[quat_index]
    y = q[quat_index + 1]
    z = q[quat_index + 2]
    w = q[quat_index + 3]
    # Eigen's unit-quaternion formula, as Pinocchio uses it (no renormalisation).
    return (
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - z * w),
        2.0 * (x * z + y * w),
        2.0 * (x * y + z * w),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - x * w),
        2.0 * (x * z - y * w),
        2.0 * (y * z + x * w),
        1.0 - 2.0 * (x * x + y * y),
    )


@numba.njit(cache=True)
def base_rotation_into(q: np.ndarray, quat_index: int, out: np.ndarray) -> None:
    """The free flyer's rotation matrix (3, 3) from its quaternion (x, y, z, w) at
    ``quat_index`` of ``q``, into ``out``."""
    R = _base_rotation(q, quat_index)
    for i in range(3):
        for j in range(3):
            out[i, j] = R[3 * i + j]


@numba.njit(cache=True)
def _apply(R: tuple, v0: float, v1: float, v2: float) -> tuple:
    """``R @ v`` for a row-major 9-tuple ``R``."""
    return (
        R[0] * v0 + R[1] * v1 + R[2] * v2,
        R[3] * v0 + R[4] * v1 + R[5] * v2,
        R[6] * v0 + R[7] * v1 + R[8] * v2,
    )


@numba.njit(cache=True)
def _place(R: tuple, p: tuple, geometry: np.ndarray, k: int) -> tuple:
    """Move across placement ``k``: ``p <- p + R t_k``, ``R <- R R_k``."""
    g = geometry[k]
    t = _apply(R, g[3, 0], g[3, 1], g[3, 2])
    c0 = _apply(R, g[0, 0], g[1, 0], g[2, 0])
    c1 = _apply(R, g[0, 1], g[1, 1], g[2, 1])
    c2 = _apply(R, g[0, 2], g[1, 2], g[2, 2])
    R_new = (c0[0], c1[0], c2[0], c0[1], c1[1], c2[1], c0[2], c1[2], c2[2])
    return R_new, (p[0] + t[0], p[1] + t[1], p[2] + t[2])


@numba.njit(cache=True)
def _turn(R: tuple, axis: int, angle_rad: float) -> tuple:
    """``R @ R_axis(angle_rad)`` (axis 0 x, 1 y, 2 z): columns i, j of the axis turn."""
    c = math.cos(angle_rad)
    s = math.sin(angle_rad)
    if axis == 0:  # columns 1, 2
        return (
            R[0], c * R[1] + s * R[2], -s * R[1] + c * R[2],
            R[3], c * R[4] + s * R[5], -s * R[4] + c * R[5],
            R[6], c * R[7] + s * R[8], -s * R[7] + c * R[8],
        )  # fmt: skip
    if axis == 1:  # columns 2, 0
        return (
            c * R[0] - s * R[2], R[1], s * R[0] + c * R[2],
            c * R[3] - s * R[5], R[4], s * R[3] + c * R[5],
            c * R[6] - s * R[8], R[7], s * R[6] + c * R[8],
        )  # fmt: skip
    return (
        c * R[0] + s * R[1], -s * R[0] + c * R[1], R[2],
        c * R[3] + s * R[4], -s * R[3] + c * R[4], R[5],
        c * R[6] + s * R[7], -s * R[6] + c * R[7], R[8],
    )  # fmt: skip


@numba.njit(cache=True)
def _start(q: np.ndarray, quat_index: int, geometry: np.ndarray) -> tuple:
    """The base rotation, and the base joint's origin relative to P (world axes)."""
    R = _base_rotation(q, quat_index)
    P = _apply(R, geometry[6, 3, 0], geometry[6, 3, 1], geometry[6, 3, 2])
    return R, (-P[0], -P[1], -P[2])


@numba.njit(cache=True)
def stance_torques_into(
    q: np.ndarray,
    q_index: np.ndarray,
    quat_index: int,
    geometry: np.ndarray,
    axes: np.ndarray,
    wrench: np.ndarray,
    out: np.ndarray,
) -> None:
    """``out[j] = -a_j . (M + (P - p_j) x F)``: the stance leg's ``J_rel^T W`` (6,) in N m.

    ``q``: the robot's configuration; ``q_index`` (6,) the leg's joints in it; ``quat_index``
    where the base quaternion (x, y, z, w) starts. ``geometry`` (7, 4, 3): rows 0..5 the leg
    joints' placements in their parents (rotation in ``[:3]``, translation in ``[3]``), row 6
    the body frame's placement in the base joint. ``axes`` (6,): each joint's axis (0 x, 1 y,
    2 z). ``wrench`` (6,): (F_x, F_y, F_z) in N, (M_x, M_y, M_z) in N m about P, world axes.
    """
    R, p = _start(q, quat_index, geometry)
    fx, fy, fz = wrench[0], wrench[1], wrench[2]
    for k in range(6):
        R, p = _place(R, p, geometry, k)
        a = axes[k]
        # r = P - p_j; the wrench's moment about p_j is M + r x F.
        rx, ry, rz = -p[0], -p[1], -p[2]
        mx = wrench[3] + ry * fz - rz * fy
        my = wrench[4] + rz * fx - rx * fz
        mz = wrench[5] + rx * fy - ry * fx
        out[k] = -(R[a] * mx + R[3 + a] * my + R[6 + a] * mz)
        R = _turn(R, a, q[q_index[k]])


@numba.njit(cache=True)
def relative_jacobian_into(
    q: np.ndarray,
    q_index: np.ndarray,
    quat_index: int,
    geometry: np.ndarray,
    axes: np.ndarray,
    out: np.ndarray,
) -> None:
    """``out[:, j] = ((P - p_j) x a_j, -a_j)`` (6, 6); arguments as :func:`stance_torques_into`."""
    R, p = _start(q, quat_index, geometry)
    for k in range(6):
        R, p = _place(R, p, geometry, k)
        a = axes[k]
        rx, ry, rz = -p[0], -p[1], -p[2]
        ax, ay, az = R[a], R[3 + a], R[6 + a]
        out[0, k] = ry * az - rz * ay
        out[1, k] = rz * ax - rx * az
        out[2, k] = rx * ay - ry * ax
        out[3, k] = -ax
        out[4, k] = -ay
        out[5, k] = -az
        R = _turn(R, a, q[q_index[k]])


@numba.njit(cache=True)
def ankle_in_hip_into(
    q: np.ndarray,
    q_index: np.ndarray,
    quat_index: int,
    geometry: np.ndarray,
    axes: np.ndarray,
    out: np.ndarray,
) -> None:
    """``out = A - H`` (3,), m, world axes; arguments as :func:`stance_torques_into`."""
    R, p = _start(q, quat_index, geometry)
    hip = p
    for k in range(6):
        R, p = _place(R, p, geometry, k)
        if k == 0:
            hip = p
        R = _turn(R, axes[k], q[q_index[k]])
    for r in range(3):
        out[r] = p[r] - hip[r]


@numba.njit(cache=True)
def _rpy_rotation(roll_rad: float, pitch_rad: float, yaw_rad: float) -> tuple:
    """``Rz(yaw) Ry(pitch) Rx(roll)`` as a row-major 9-tuple (Pinocchio's ``rpyToMatrix``)."""
    cr, sr = math.cos(roll_rad), math.sin(roll_rad)
    cp, sp = math.cos(pitch_rad), math.sin(pitch_rad)
    cy, sy = math.cos(yaw_rad), math.sin(yaw_rad)
    return (
        cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
        sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
        -sp, cp * sr, cp * cr,
    )  # fmt: skip


@numba.njit(cache=True)
def _rpy_of(R: tuple) -> tuple:
    """(roll, pitch, yaw) (rad) with ``R = Rz(yaw) Ry(pitch) Rx(roll)``, R a row-major 9-tuple;
    the pitch in [-pi/2, pi/2]."""
    return (
        math.atan2(R[7], R[8]),
        math.asin(min(1.0, max(-1.0, -R[6]))),
        math.atan2(R[3], R[0]),
    )


@numba.njit(cache=True)
def base_rpy(q: np.ndarray, quat_index: int) -> tuple:
    """(roll, pitch, yaw) (rad) of the free-flyer base of ``q``, its quaternion (x, y, z, w) at
    ``quat_index``: ``R = Rz(yaw) Ry(pitch) Rx(roll)``, the pitch in [-pi/2, pi/2]."""
    return _rpy_of(_base_rotation(q, quat_index))


@numba.njit(cache=True)
def _swing_ik(
    R: tuple,
    d0: float,
    d1: float,
    d2: float,
    yaw_rad: float,
    geometry: np.ndarray,
    lengths_m: np.ndarray,
    pitch_axis: bool,
    out: np.ndarray,
) -> float:
    """The closed form of :func:`swing_ik_into` for the body rotation ``R`` (row-major 9-tuple)
    and the target ``d`` from the hip point, world axes; ``pitch_axis``: ``d`` is the ankle pitch
    axis's point (the ankle pitch joint's origin) instead of the ankle point."""
    h0, l1, l2, a0 = lengths_m[0], lengths_m[1], lengths_m[2], lengths_m[3]
    R, _ = _place(R, (0.0, 0.0, 0.0), geometry, 0)
    R = _turn(R, 2, yaw_rad)
    # The target and the world's up direction in the hip yaw frame: r = R^T d, n = R^T e_z.
    rx = R[0] * d0 + R[3] * d1 + R[6] * d2
    ry = R[1] * d0 + R[4] * d1 + R[7] * d2
    rz = R[2] * d0 + R[5] * d1 + R[8] * d2
    nx, ny, nz = R[6], R[7], R[8]
    # Hip roll: the leg's plane (the pitch axes are its normal) contains the target (both the
    # ankle point and the ankle pitch axis's point lie in it).
    roll = math.atan2(ry, -rz)
    c, s = math.cos(roll), math.sin(roll)
    # Into the rolled frame, Rx(-roll): the target lands in its x-z plane.
    tz = -s * ry + c * rz
    mx, my, mz = nx, c * ny + s * nz, -s * ny + c * nz
    # Level sole: Ry(beta) Rx(ankle_roll) e_z = m, beta the foot's pitch in the leg's plane.
    beta = math.atan2(mx, mz)
    ankle_roll = math.atan2(-my, math.sqrt(mx * mx + mz * mz))
    # The ankle pitch axis sits a0 up the ankle link from the ankle point; seen from the hip
    # pitch axis (h0 below the roll axis) it is the two-link leg's end point (x, z).
    if pitch_axis:
        x = rx
        z = tz + h0
    else:
        x = rx + a0 * math.sin(beta)
        z = tz + a0 * math.cos(beta) + h0
    distance = math.sqrt(x * x + z * z)
    cos_k = (x * x + z * z - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    cos_k = min(1.0, max(-1.0, cos_k))
    knee = math.acos(cos_k)
    # As planar_leg.two_link_ik: the thigh leads the hip-ankle line by the knee's opening.
    gamma = math.atan2(-x, -z)
    alpha = math.atan2(l2 * math.sin(knee), l1 + l2 * math.cos(knee))
    hip_pitch = gamma - alpha
    out[0] = yaw_rad
    out[1] = roll
    out[2] = hip_pitch
    out[3] = knee
    ankle_pitch = beta - hip_pitch - knee
    # Into [-pi, pi]: the three pitch angles' sum is beta only modulo a turn.
    out[4] = ankle_pitch - 2.0 * math.pi * round(ankle_pitch / (2.0 * math.pi))
    out[5] = ankle_roll
    return distance


@numba.njit(cache=True)
def swing_ik_into(
    target_m: np.ndarray,
    body_rpy_rad: np.ndarray,
    yaw_rad: float,
    geometry: np.ndarray,
    lengths_m: np.ndarray,
    out: np.ndarray,
) -> float:
    """Joint angles (6,) that put the ankle at ``target_m`` with the sole level; closed form.

    ``target_m`` (3,): the ankle point relative to the hip point, world axes (m).
    ``body_rpy_rad`` (3,): the body's roll, pitch, yaw (``R = Rz Ry Rx``). ``yaw_rad``: the hip
    yaw joint's angle. ``geometry``: as in :func:`stance_torques_into` (only the hip yaw
    placement's rotation is read). ``lengths_m`` (4,): hip roll axis to hip pitch axis, thigh,
    shin, ankle pitch axis to ankle roll axis. A target out of reach is pulled onto the
    workspace's boundary (the knee straight, or folded at pi).

    Returns
    -------
    float
        The distance from the hip pitch axis to the ankle pitch axis that the target asks for
        (m); the target is reached when it lies within ``[|L1 - L2|, L1 + L2]``.
    """
    R = _rpy_rotation(body_rpy_rad[0], body_rpy_rad[1], body_rpy_rad[2])
    return _swing_ik(
        R, target_m[0], target_m[1], target_m[2], yaw_rad, geometry, lengths_m, False, out
    )


@numba.njit(cache=True)
def swing_ik_rotation_into(
    target_m: np.ndarray,
    rotation: np.ndarray,
    yaw_rad: float,
    geometry: np.ndarray,
    lengths_m: np.ndarray,
    pitch_axis: bool,
    out: np.ndarray,
) -> float:
    """:func:`swing_ik_into` with the body's rotation matrix ``rotation`` (3, 3) given.

    ``pitch_axis`` True: ``target_m`` is the ankle pitch axis's point (the ankle pitch joint's
    origin) relative to the hip point, as the 3D Turkey Walking swing plans it; False: the
    ankle point, as :func:`swing_ik_into`. ``rotation`` need not be orthonormal: a tick that
    differences its targets over a control period passes ``R + dt [omega]x R``.
    """
    R = (
        rotation[0, 0], rotation[0, 1], rotation[0, 2],
        rotation[1, 0], rotation[1, 1], rotation[1, 2],
        rotation[2, 0], rotation[2, 1], rotation[2, 2],
    )  # fmt: skip
    return _swing_ik(
        R, target_m[0], target_m[1], target_m[2], yaw_rad, geometry, lengths_m, pitch_axis, out
    )


def _ik_lengths(robot: Robot, names: tuple[str, ...], geometry: np.ndarray) -> np.ndarray:
    """Hip pitch drop, thigh, shin, ankle roll drop (m), checking the closed form's structure.

    The swing IK's closed form needs the hip yaw and roll axes to meet (no offset between
    them), and every joint below to hang straight down from the one above (identity rotations,
    offsets along -z): M2's structure, as :func:`biped.robots.build.build_m2` builds it.
    """
    for k in range(1, 6):
        rotation, translation = geometry[k, :3], geometry[k, 3]
        straight = np.abs(rotation - np.eye(3)).max() <= _GEOMETRY_TOL
        along_z = np.abs(translation[:2]).max() <= _GEOMETRY_TOL and (
            translation[2] < 0.0 if k > 1 else abs(translation[2]) <= _GEOMETRY_TOL
        )
        if not (straight and along_z):
            where = "at the hip yaw joint's origin" if k == 1 else "straight below its parent"
            raise ValueError(
                f"robot {robot.name!r}: joint {names[k]!r} is not {where} (placement "
                f"{translation.tolist()}); SpatialLeg's swing IK needs M2's structure"
            )
    return np.array([-geometry[k, 3, 2] for k in (2, 3, 4, 5)])


@numba.njit(cache=True)
def ankle_torque_bounds_into(
    normal_force_n: float,
    ground_force_x_n: float,
    ground_force_y_n: float,
    ankle_roll_rad: float,
    sole: np.ndarray,
    margin_m: float,
    out: np.ndarray,
) -> None:
    """Ankle pitch and roll torque intervals that keep the centre of pressure on the sole.

    ``sole`` (5,): toe ahead of and heel behind the ankle point, half the width, the sole
    below the ankle point, the ankle pitch axis above it (m). The ground's force on the foot,
    foot axes: ``normal_force_n`` (N, along the sole's normal), ``ground_force_x_n`` and
    ``ground_force_y_n`` (N, along the foot's x and y). Writes ``out`` (4,) = (pitch low, pitch
    high, roll low, roll high), N m; all zero without load. See :class:`SoleRectangle`.
    """
    if normal_force_n <= 0.0:
        for i in range(4):
            out[i] = 0.0
        return
    toe, heel, half_width, depth, pitch_above = sole[0], sole[1], sole[2], sole[3], sole[4]
    fn, fx, fy = normal_force_n, ground_force_x_n, ground_force_y_n
    c6, s6 = math.cos(ankle_roll_rad), math.sin(ankle_roll_rad)
    y_room = half_width - margin_m
    out[2] = -y_room * fn - depth * fy
    out[3] = y_room * fn - depth * fy
    # tau_pitch = x_c g - y_c F_x sin(roll) + (d cos(roll) + a0) F_x, g = F_n cos + F_y sin;
    # the interval holds for every y_c the roll interval allows.
    g = fn * c6 + fy * s6
    shift = (depth * c6 + pitch_above) * fx
    spread = abs(fx * s6) * y_room
    low = shift + g * (margin_m - heel) + spread
    high = shift + g * (toe - margin_m) - spread
    if g <= 0.0 or low > high:
        # No pitch torque keeps the pressure on the sole for every allowed roll torque.
        low = high = shift + 0.5 * g * (toe - heel)
    out[0] = low
    out[1] = high


class AnkleTorqueBounds(NamedTuple):
    """The ankle torques (N m) that keep the centre of pressure on the sole.

    Attributes
    ----------
    pitch_low_nm, pitch_high_nm : float
        The ankle pitch joint's torque interval (positive presses the toe down).
    roll_low_nm, roll_high_nm : float
        The ankle roll joint's torque interval (positive presses the right edge down).
    """

    pitch_low_nm: float
    pitch_high_nm: float
    roll_low_nm: float
    roll_high_nm: float


@dataclass(frozen=True)
class SoleRectangle:
    """The sole as the centre of pressure sees it, and the ankle torques it allows.

    A flat foot on the ground, with the ground's force ``f = (F_x, F_y, F_n)`` (foot axes) at
    the centre of pressure ``c = (x_c, y_c, -d)`` (from the ankle point, ``d`` the sole's
    depth). The foot and the ankle link are light, so the joint torques balance the ground's
    moment: about the roll axis (the foot's x axis, through the ankle point), and about the
    pitch axis (``a0`` up the ankle link, turned by the ankle roll angle ``r``)::

        tau_roll  = -(y_c F_n + d F_y)
        tau_pitch = x_c (F_n cos r + F_y sin r) - y_c F_x sin r + (d cos r + a0) F_x

    With ``x_c`` and ``y_c`` kept ``margin_m`` inside the rectangle, the roll interval is exact;
    the pitch interval is the one that holds for every ``y_c`` of it (exact when ``r = 0`` or
    ``F_x = 0``). The foot's own weight is neglected (0.2 N m on M2).

    Attributes
    ----------
    toe_ahead_of_ankle_m, heel_behind_ankle_m : float
        Where the sole ends ahead of and behind the ankle point (m).
    half_width_m : float
        Half the sole's width (m); the ankle point is midway.
    sole_below_ankle_m : float
        ``d`` (m).
    pitch_axis_above_ankle_m : float
        ``a0``: the ankle pitch axis above the ankle roll axis (m).
    """

    toe_ahead_of_ankle_m: float
    heel_behind_ankle_m: float
    half_width_m: float
    sole_below_ankle_m: float
    pitch_axis_above_ankle_m: float

    @classmethod
    def from_spec(cls, spec) -> SoleRectangle:
        """The sole of an :class:`~biped.robots.specs.M2Spec`."""
        return cls(
            spec.toe_ahead_of_ankle_m,
            spec.heel_behind_ankle_m,
            spec.foot_width_m / 2.0,
            spec.sole_below_ankle_m,
            spec.ankle_roll_below_pitch_m,
        )

    @cached_property
    def array(self) -> np.ndarray:
        """(toe, heel, half width, sole depth, pitch axis height), m: the kernel's ``sole``."""
        return np.array(
            [
                self.toe_ahead_of_ankle_m,
                self.heel_behind_ankle_m,
                self.half_width_m,
                self.sole_below_ankle_m,
                self.pitch_axis_above_ankle_m,
            ]
        )

    def ankle_torque_bounds(
        self,
        normal_force_n: float,
        margin_m: float,
        ground_force_x_n: float = 0.0,
        ground_force_y_n: float = 0.0,
        ankle_roll_rad: float = 0.0,
    ) -> AnkleTorqueBounds:
        """The pitch and roll torque intervals that keep the pressure ``margin_m`` inside.

        ``normal_force_n``, ``ground_force_x_n``, ``ground_force_y_n``: the ground's force on
        the foot (N, foot axes); ``ankle_roll_rad``: the ankle roll joint's angle. Without load
        (``normal_force_n <= 0``) there is no room: all four bounds are 0.

        Raises
        ------
        ValueError
            If ``margin_m`` is not in ``[0, min(toe, heel, half width))`` or an input is not
            finite.
        """
        room = min(self.toe_ahead_of_ankle_m, self.heel_behind_ankle_m, self.half_width_m)
        if not 0.0 <= margin_m < room:
            raise ValueError(f"margin_m must be in [0, {room}) m, got {margin_m!r}")
        out = np.empty(4)
        values = (normal_force_n, ground_force_x_n, ground_force_y_n, ankle_roll_rad)
        ankle_torque_bounds_into(*map(float, values), self.array, float(margin_m), out)
        bounds = AnkleTorqueBounds(*out.tolist())
        if not math.isfinite(sum(bounds)):
            # A non-finite input reaches the output; name it (the slow path only).
            names = ("normal_force_n", "ground_force_x_n", "ground_force_y_n", "ankle_roll_rad")
            for name, value in zip(names, values, strict=True):
                if not math.isfinite(value):
                    raise ValueError(f"{name} must be finite, got {value!r}")
        return bounds


def _read_leg(robot: Robot, side: str) -> tuple[list[int], np.ndarray, np.ndarray, int, int]:
    """Joint ids, geometry (7, 4, 3), axes, the base's quaternion index and body frame id."""
    model = robot.model
    names = [f"{side}_{j}" for j in LEG_JOINTS]
    ids = []
    for name, axis in zip(names, LEG_AXES, strict=True):
        if not model.existJointName(name):
            raise ValueError(f"robot {robot.name!r} has no joint {name!r}: not a six-joint 3D leg")
        jid = model.getJointId(name)
        found = _SHORTNAME_AXIS.get(model.joints[jid].shortname())
        if found != axis:
            raise ValueError(
                f"joint {name!r} of robot {robot.name!r} is a {model.joints[jid].shortname()}; "
                f"SpatialLeg needs a revolute joint about {'xyz'[axis]}"
            )
        ids.append(jid)
    body = robot.frame_id("body")
    base = model.frames[body].parentJoint
    if model.joints[base].shortname() != "JointModelFreeFlyer":
        raise ValueError(f"robot {robot.name!r}: the body frame is not on a free-flyer base")
    parents = [base] + ids[:-1]
    for jid, parent, name in zip(ids, parents, names, strict=True):
        if model.parents[jid] != parent:
            raise ValueError(f"joint {name!r}: its parent is not the joint above it in the leg")
    geometry = np.zeros((7, 4, 3))
    for k, jid in enumerate(ids):
        placement = model.jointPlacements[jid]
        geometry[k, :3] = placement.rotation
        geometry[k, 3] = placement.translation
    placement = model.frames[body].placement
    geometry[6, :3] = placement.rotation
    geometry[6, 3] = placement.translation
    return ids, geometry, np.array(LEG_AXES, dtype=np.int64), model.joints[base].idx_q + 3, body


class SpatialLeg:
    """One six-joint leg of a 3D biped: its stance VMC transform, kinematics and swing IK.

    Parameters
    ----------
    robot : Robot
        A 3D robot of M2's structure (free-flyer base carrying the ``body`` frame; per side the
        joints ``{side}_hip_yaw`` (z), ``_hip_roll`` (x), ``_hip_pitch`` (y), ``_knee`` (y),
        ``_ankle_pitch`` (y), ``_ankle_roll`` (x) in a chain).
    side : str
        ``"left"`` or ``"right"``.

    Attributes
    ----------
    side : str
        The side.
    joint_names : tuple of str
        The six joints, body to foot.
    q_index, v_index : numpy.ndarray
        Shape (6,), int: where those joints sit in q, and in v (and in a full-size tau).
    foot_frame, sole_frame, body_frame : str
        Frame names: the foot (origin at the ankle point), the sole (below it), the body.
    geometry : numpy.ndarray
        Shape (7, 4, 3): the joints' placements and the body frame's (see
        :func:`stance_torques_into`), read from the model.
    axes : numpy.ndarray
        Shape (6,), int: each joint's axis, 0 x, 1 y, 2 z.
    quat_index : int
        Where the base quaternion (x, y, z, w) starts in q.
    lengths_m : numpy.ndarray
        Shape (4,): hip roll axis to hip pitch axis, thigh, shin, ankle pitch axis to ankle
        roll axis (m), for :func:`swing_ik_into`.
    sole : SoleRectangle
        The sole, from the robot's spec.

    The ``*_into`` kernels take these arrays; a Numba-compiled controller calls them directly,
    without the Python method's dispatch.
    """

    def __init__(self, robot: Robot, side: str) -> None:
        if side not in ("left", "right"):
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        if robot.planar:
            raise ValueError(f"robot {robot.name!r} is planar; SpatialLeg needs a 3D robot")
        ids, geometry, axes, quat_index, _ = _read_leg(robot, side)
        model = robot.model
        self.robot = robot
        self.side = side
        self.joint_names = tuple(f"{side}_{j}" for j in LEG_JOINTS)
        self.q_index = np.array([model.joints[j].idx_q for j in ids], dtype=np.int64)
        self.v_index = np.array([model.joints[j].idx_v for j in ids], dtype=np.int64)
        self.body_frame = "body"
        self.foot_frame = f"{side}_foot"
        self.sole_frame = f"{side}_sole"
        robot.frame_id(self.foot_frame)
        self.geometry = geometry
        self.axes = axes
        self.quat_index = int(quat_index)
        self.lengths_m = _ik_lengths(robot, self.joint_names, geometry)
        self.sole = SoleRectangle.from_spec(robot.spec)

    def stance_torques(self, q: np.ndarray, wrench: np.ndarray) -> np.ndarray:
        """``tau = J_rel^T W`` (6,), N m, in :attr:`joint_names` order.

        The torques with which the stance leg (foot held still) exerts ``wrench`` on the body:
        (F_x, F_y, F_z) in N and (M_x, M_y, M_z) in N m about the body frame's origin, world
        axes. The same as ``FrameVMC(robot, "body", foot_frame).torques(q, wrench)[v_index]``.
        """
        out = np.empty(6)
        stance_torques_into(
            np.asarray(q, dtype=np.float64),
            self.q_index,
            self.quat_index,
            self.geometry,
            self.axes,
            np.asarray(wrench, dtype=np.float64),
            out,
        )
        return out

    def relative_jacobian(self, q: np.ndarray) -> np.ndarray:
        """``J_rel`` (6, 6): the leg's joint rates to the body's twist relative to the foot.

        Rows: linear velocity of the body frame's origin, then angular velocity, world axes;
        columns in :attr:`joint_names` order. ``FrameVMC.relative_jacobian(q)[:, v_index]``.
        """
        out = np.empty((6, 6))
        relative_jacobian_into(
            np.asarray(q, dtype=np.float64),
            self.q_index,
            self.quat_index,
            self.geometry,
            self.axes,
            out,
        )
        return out

    def ankle_in_hip(self, q: np.ndarray) -> np.ndarray:
        """The ankle point relative to the hip point (3,), m, world-aligned axes.

        Hip point: where the hip yaw and roll axes meet (the hip yaw joint's origin). Ankle
        point: the ankle roll joint's origin (the foot frame's origin).
        """
        out = np.empty(3)
        ankle_in_hip_into(
            np.asarray(q, dtype=np.float64),
            self.q_index,
            self.quat_index,
            self.geometry,
            self.axes,
            out,
        )
        return out

    def swing_ik(
        self,
        ankle_target_m: np.ndarray,
        body_rpy_rad: np.ndarray,
        yaw_rad: float = 0.0,
        strict: bool = False,
    ) -> np.ndarray:
        """Joint angles (6,) that put the ankle at ``ankle_target_m`` with the sole level.

        Parameters
        ----------
        ankle_target_m : numpy.ndarray
            Shape (3,): the ankle point relative to the hip point, world-aligned axes (m), as
            :meth:`ankle_in_hip` measures it.
        body_rpy_rad : numpy.ndarray
            Shape (3,): the body's roll, pitch and yaw (rad), ``R = Rz(yaw) Ry(pitch) Rx(roll)``.
        yaw_rad : float
            The hip yaw joint's angle, relative to the body (rad).
        strict : bool
            Raise on a target out of reach instead of clamping.

        Returns
        -------
        numpy.ndarray
            Angles in :attr:`joint_names` order: the sole's normal along world +z, the knee
            bent the natural way (``0 <= knee <= pi``), the leg below the hip.

        Raises
        ------
        ValueError
            For inputs that are not finite 3-vectors; with ``strict``, for a target out of
            reach. Without ``strict`` such a target is clamped: the leg points at it with the
            knee straight (or fully folded), the sole still level. That is what a swing leg
            asked to reach for the ground at the end of its swing should do, and a control
            tick must not raise.
        """
        target = np.asarray(ankle_target_m, dtype=np.float64)
        rpy = np.asarray(body_rpy_rad, dtype=np.float64)
        for name, value in (("ankle_target_m", target), ("body_rpy_rad", rpy)):
            if value.shape != (3,):
                raise ValueError(f"{name} must have shape (3,), got {value!r}")
        out = np.empty(6)
        distance = swing_ik_into(target, rpy, float(yaw_rad), self.geometry, self.lengths_m, out)
        # Every input reaches the distance: a non-finite one makes it non-finite.
        if not math.isfinite(distance):
            for name, value in (("ankle_target_m", target), ("body_rpy_rad", rpy)):
                if not np.isfinite(value).all():
                    raise ValueError(f"{name} must be 3 finite numbers, got {value!r}")
            raise ValueError(f"yaw_rad must be finite, got {yaw_rad!r}")
        if strict:
            _, l1, l2, _ = self.lengths_m
            low, high = abs(l1 - l2), l1 + l2
            if not (low - _REACH_TOL <= distance <= high + _REACH_TOL):
                raise ValueError(
                    f"ankle_target_m = {target.tolist()} is out of reach of the {self.side} "
                    f"leg: the hip pitch axis to ankle pitch axis distance must be within "
                    f"[{low}, {high}] m, the target asks for {distance} m"
                )
        return out

    def ankle_torque_bounds(
        self,
        normal_force_n: float,
        margin_m: float,
        ground_force_x_n: float = 0.0,
        ground_force_y_n: float = 0.0,
        ankle_roll_rad: float = 0.0,
    ) -> AnkleTorqueBounds:
        """:meth:`SoleRectangle.ankle_torque_bounds` of this leg's sole (:attr:`sole`)."""
        return self.sole.ankle_torque_bounds(
            normal_force_n, margin_m, ground_force_x_n, ground_force_y_n, ankle_roll_rad
        )


# -- the sensing of a 3D tick in one call ---------------------------------------------------

#: The body's attitude and velocity, in the heading frame (world axes turned by the body's yaw).
BODY_STATE_DTYPE = np.dtype(
    [
        ("roll_rad", np.float64),
        ("pitch_rad", np.float64),
        ("yaw_rad", np.float64),
        ("forward_speed_mps", np.float64),
        ("lateral_speed_mps", np.float64),
        ("vertical_speed_mps", np.float64),
        ("roll_rate_radps", np.float64),
        ("pitch_rate_radps", np.float64),
        ("yaw_rate_radps", np.float64),
    ]
)
#: One leg's geometry and load: positions in the heading frame (m), forces (N). The ankle point
#: is the ankle roll joint's origin; the pitch axis's point the ankle pitch joint's origin (the
#: point the 3D Turkey Walking swing plans), ``a0`` above it along the ankle link.
LEG_STATE_DTYPE = np.dtype(
    [
        ("ankle_ahead_of_body_m", np.float64),
        ("ankle_left_of_body_m", np.float64),
        ("ankle_above_body_m", np.float64),
        ("ankle_ahead_of_hip_m", np.float64),
        ("ankle_left_of_hip_m", np.float64),
        ("ankle_above_hip_m", np.float64),
        ("pitch_axis_ahead_of_body_m", np.float64),
        ("pitch_axis_left_of_body_m", np.float64),
        ("pitch_axis_above_body_m", np.float64),
        ("body_above_sole_m", np.float64),
        ("foot_load_n", np.float64),
        ("heel_load_n", np.float64),
        ("ground_force_x_n", np.float64),
        ("ground_force_y_n", np.float64),
        ("ground_force_normal_n", np.float64),
        ("ankle_roll_rad", np.float64),
        ("toe_ahead_of_body_m", np.float64),
        ("toe_left_of_body_m", np.float64),
        ("toe_above_body_m", np.float64),
    ]
)


@numba.njit(cache=True)
def sense_into(
    q: np.ndarray,
    v: np.ndarray,
    point_force_n: np.ndarray,
    q_index: np.ndarray,
    quat_index: int,
    geometry: np.ndarray,
    axes: np.ndarray,
    foot_points: np.ndarray,
    heel_points: np.ndarray,
    sole_below_ankle_m: float,
    toe_ahead_of_ankle_m: float,
    body: np.ndarray,
    legs: np.ndarray,
    rows: np.ndarray,
) -> None:
    """Everything a 3D Turkey Walking tick reads of its sensors, both legs, in one call.

    Parameters
    ----------
    q, v : numpy.ndarray
        Configuration (nq,) and velocity (nv,); the base velocity in the body frame, as
        Pinocchio's free flyer has it (its linear part at the base origin).
    point_force_n : numpy.ndarray
        (n_points, 3) the ground's force on each contact point, world axes (N).
    q_index, geometry : numpy.ndarray
        (2, 6) and (2, 7, 4, 3): :attr:`SpatialLeg.q_index` and :attr:`SpatialLeg.geometry`
        of the left and the right leg; ``quat_index`` and ``axes`` as in
        :func:`stance_torques_into`.
    foot_points, heel_points : numpy.ndarray
        (2, k) and (2, m), int: each foot's contact points, and those of its heel.
    sole_below_ankle_m : float
        The sole below the ankle point (m).
    toe_ahead_of_ankle_m : float
        The sole's toe edge ahead of the ankle point along the sole (m): the ``toe_*`` fields
        are the toe edge's middle, on the sole.
    body : numpy.ndarray
        (1,) of :data:`BODY_STATE_DTYPE`, written.
    legs : numpy.ndarray
        (2,) of :data:`LEG_STATE_DTYPE`, written; the ground force in the foot's axes.
    rows : numpy.ndarray
        (2, 6, 6), written: each leg's ``J_rel^T`` (joint torques = ``rows @ W``).
    """
    R0 = _base_rotation(q, quat_index)
    b = body[0]
    b.roll_rad, b.pitch_rad, b.yaw_rad = _rpy_of(R0)
    cy, sy = math.cos(b.yaw_rad), math.sin(b.yaw_rad)
    lin = _apply(R0, v[0], v[1], v[2])
    ang = _apply(R0, v[3], v[4], v[5])
    b.forward_speed_mps = cy * lin[0] + sy * lin[1]
    b.lateral_speed_mps = -sy * lin[0] + cy * lin[1]
    b.vertical_speed_mps = lin[2]
    b.roll_rate_radps = cy * ang[0] + sy * ang[1]
    b.pitch_rate_radps = -sy * ang[0] + cy * ang[1]
    b.yaw_rate_radps = ang[2]
    for leg in range(2):
        g = geometry[leg]
        R, p = _start(q, quat_index, g)
        hip = p
        pitch_axis = p
        for k in range(6):
            R, p = _place(R, p, g, k)
            if k == 0:
                hip = p
            elif k == 4:
                pitch_axis = p
            a = axes[k]
            rx, ry, rz = -p[0], -p[1], -p[2]
            ax, ay, az = R[a], R[3 + a], R[6 + a]
            rows[leg, k, 0] = ry * az - rz * ay
            rows[leg, k, 1] = rz * ax - rx * az
            rows[leg, k, 2] = rx * ay - ry * ax
            rows[leg, k, 3] = -ax
            rows[leg, k, 4] = -ay
            rows[leg, k, 5] = -az
            R = _turn(R, a, q[q_index[leg, k]])
        s = legs[leg]
        # p: the ankle point from P; R: the foot's rotation.
        s.ankle_ahead_of_body_m = cy * p[0] + sy * p[1]
        s.ankle_left_of_body_m = -sy * p[0] + cy * p[1]
        s.ankle_above_body_m = p[2]
        dx, dy = p[0] - hip[0], p[1] - hip[1]
        s.ankle_ahead_of_hip_m = cy * dx + sy * dy
        s.ankle_left_of_hip_m = -sy * dx + cy * dy
        s.ankle_above_hip_m = p[2] - hip[2]
        s.pitch_axis_ahead_of_body_m = cy * pitch_axis[0] + sy * pitch_axis[1]
        s.pitch_axis_left_of_body_m = -sy * pitch_axis[0] + cy * pitch_axis[1]
        s.pitch_axis_above_body_m = pitch_axis[2]
        s.body_above_sole_m = sole_below_ankle_m * R[8] - p[2]
        # The toe edge's middle: ahead along the foot's x axis, down along its z axis.
        ta, sb = toe_ahead_of_ankle_m, sole_below_ankle_m
        tx = p[0] + ta * R[0] - sb * R[2]
        ty = p[1] + ta * R[3] - sb * R[5]
        s.toe_ahead_of_body_m = cy * tx + sy * ty
        s.toe_left_of_body_m = -sy * tx + cy * ty
        s.toe_above_body_m = p[2] + ta * R[6] - sb * R[8]
        fx = fy = fz = 0.0
        for i in foot_points[leg]:
            fx += point_force_n[i, 0]
            fy += point_force_n[i, 1]
            fz += point_force_n[i, 2]
        heel = 0.0
        for i in heel_points[leg]:
            heel += point_force_n[i, 2]
        s.foot_load_n = fz
        s.heel_load_n = heel
        s.ground_force_x_n = R[0] * fx + R[3] * fy + R[6] * fz
        s.ground_force_y_n = R[1] * fx + R[4] * fy + R[7] * fz
        s.ground_force_normal_n = R[2] * fx + R[5] * fy + R[8] * fz
        s.ankle_roll_rad = q[q_index[leg, 5]]


@numba.njit(cache=True)
def single_support_into(
    rows: np.ndarray,
    wrench: np.ndarray,
    ankle_pitch_nm: float,
    ankle_roll_nm: float,
    tau_out: np.ndarray,
) -> float:
    """Single support: choose ``F_x, F_y`` so that the ankles carry the given torques.

    A foot on the ground cannot take any ankle torque (its sole bounds them), so the tick
    commands ``F_z`` and the moment ``M`` and lets the horizontal force follow from the two
    ankle rows of ``J_rel^T``: ``rows[4] . W = ankle_pitch_nm`` and ``rows[5] . W =
    ankle_roll_nm``, a 2x2 linear system in ``(F_x, F_y)``. Writes ``F_x, F_y`` into ``wrench``
    (6,), the leg's six torques into ``tau_out`` (6,), and returns the system's determinant
    (N m / N squared; near zero when the leg is stretched along the horizontal).
    """
    a, c = rows[4, 0], rows[4, 1]
    d, e = rows[5, 0], rows[5, 1]
    r4 = ankle_pitch_nm
    r5 = ankle_roll_nm
    for i in range(2, 6):
        r4 -= rows[4, i] * wrench[i]
        r5 -= rows[5, i] * wrench[i]
    det = a * e - c * d
    wrench[0] = (e * r4 - c * r5) / det
    wrench[1] = (a * r5 - d * r4) / det
    for k in range(6):
        total = 0.0
        for i in range(6):
            total += rows[k, i] * wrench[i]
        tau_out[k] = total
    return det


class LegPairSensing:
    """Both legs of a 3D robot sensed in one Numba call (:func:`sense_into`).

    Parameters
    ----------
    robot : Robot
        A 3D robot of M2's structure.

    Attributes
    ----------
    legs : tuple of SpatialLeg
        The left and the right leg.
    body : numpy.ndarray
        (1,) of :data:`BODY_STATE_DTYPE`: the last :meth:`sense` call's body state.
    leg_state : numpy.ndarray
        (2,) of :data:`LEG_STATE_DTYPE`, left then right.
    rows : numpy.ndarray
        (2, 6, 6): each leg's ``J_rel^T``.
    """

    def __init__(self, robot: Robot) -> None:
        self.legs = (SpatialLeg(robot, "left"), SpatialLeg(robot, "right"))
        self.q_index = np.stack([leg.q_index for leg in self.legs])
        self.geometry = np.stack([leg.geometry for leg in self.legs])
        self.axes = self.legs[0].axes
        self.quat_index = self.legs[0].quat_index
        feet = [robot.contact_points_of(side) for side in ("left", "right")]
        heels = [[i for i in f if robot.contact_points[i].local_position_m[0] < 0.0] for f in feet]
        if len({len(f) for f in feet}) != 1 or len({len(h) for h in heels}) != 1 or not heels[0]:
            raise ValueError(f"robot {robot.name!r}: the feet's contact points do not pair up")
        self.foot_points = np.array(feet, dtype=np.int64)
        self.heel_points = np.array(heels, dtype=np.int64)
        self.sole_below_ankle_m = float(robot.spec.sole_below_ankle_m)
        self.toe_ahead_of_ankle_m = float(robot.spec.toe_ahead_of_ankle_m)
        self.body = np.zeros(1, dtype=BODY_STATE_DTYPE)
        self.leg_state = np.zeros(2, dtype=LEG_STATE_DTYPE)
        self.rows = np.zeros((2, 6, 6))

    def sense(
        self, q: np.ndarray, v: np.ndarray, point_force_n: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Fill and return (:attr:`body`, :attr:`leg_state`, :attr:`rows`); reused each call."""
        sense_into(
            q,
            v,
            point_force_n,
            self.q_index,
            self.quat_index,
            self.geometry,
            self.axes,
            self.foot_points,
            self.heel_points,
            self.sole_below_ankle_m,
            self.toe_ahead_of_ankle_m,
            self.body,
            self.leg_state,
            self.rows,
        )
        return self.body, self.leg_state, self.rows
