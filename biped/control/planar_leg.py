"""The planar three-link stance leg, derived by hand: kinematics, Jacobian, VMC transform, IK.

This module is teaching material: every formula is written out so it can be checked on paper.
:mod:`biped.control.vmc` computes the same transform from Pinocchio's frame Jacobians; the tests
require both to agree to 1e-10 at thousands of random configurations.

Conventions (``shared/design/ROBOTS.md``)
-----------------------------------------
x forward, z up. Every joint turns about +y, and a positive rotation turns +x towards -z. For one
leg, with body pitch ``p`` and joint angles hip ``h``, knee ``k``, ankle ``a``, define the absolute
angles of the links, measured from the downward vertical and positive backward::

    thigh   th1 = p + h
    shin    th2 = p + h + k
    foot    phi = p + h + k + a      (0: sole level)

so that, with thigh length ``L1`` and shin length ``L2``, the knee and the ankle are::

    knee  = hip  - L1 (sin th1, cos th1)
    ankle = knee - L2 (sin th2, cos th2)

Derivation of the stance-leg transform
--------------------------------------
On the stance leg the foot is the base and the body is the end effector. Seen from the ankle, the
hip and the body pitch are::

    x = x_hip - x_ankle = L1 sin th1 + L2 sin th2
    z = z_hip - z_ankle = L1 cos th1 + L2 cos th2
    p = phi - a - k - h

With the foot still (``phi`` constant), ``th2 = phi - a`` and ``th1 = phi - a - k``, so ankle
motion turns both links and knee motion turns only the thigh; the hip joint turns only the body.
Differentiating with respect to the joint angles ordered (a, k, h) gives the 3x3 Jacobian
``J = d(x, z, p) / d(a, k, h)``::

            a                          k              h
    x  [ -(L1 cos th1 + L2 cos th2)   -L1 cos th1     0 ]
    z  [  (L1 sin th1 + L2 sin th2)    L1 sin th1     0 ]
    p  [ -1                           -1             -1 ]

By virtual work, joint torques ``tau`` produce on the body (relative to the foot) the wrench
``F = (F_x, F_z, M_y)``, applied at the hip, when their power equals the power of ``F`` for every
joint motion: ``tau . qdot = F . (J qdot)``, hence

    tau = J^T F

Written out::

    tau_a = -(L1 cos th1 + L2 cos th2) F_x + (L1 sin th1 + L2 sin th2) F_z - M_y
    tau_k = -L1 cos th1 F_x + L1 sin th1 F_z - M_y
    tau_h = -M_y

Read the rows: the hip joint alone sets the body's pitch moment (its torque acts on the body with
the opposite sign); the knee adds what the thigh's lever needs for the force; the ankle, at the
far end, carries the moment of the force about the ankle, ``x F_z - z F_x``, minus ``M_y``.

Inverting the first row gives the horizontal force that a given ankle torque implies, which is
how single support works when the ankle torque is set by the local speed controller::

    F_x = (x F_z - M_y - tau_a) / z        since  -(L1 cos th1 + L2 cos th2) = -z
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True)
def stance_kinematics(
    pitch_rad: float,
    hip_rad: float,
    knee_rad: float,
    ankle_rad: float,
    thigh_length_m: float,
    shin_length_m: float,
) -> tuple[float, float, float, float, float, float]:
    """Hip position relative to the ankle, the foot angle, and the two link sines and cosines.

    Returns
    -------
    x_m, z_m, foot_angle_rad, th1_rad, th2_rad, unused : tuple of float
        ``x, z`` of the hip relative to the ankle (m), the foot's absolute angle ``phi`` and the
        thigh and shin absolute angles (rad); the last entry is 0.
    """
    th1 = pitch_rad + hip_rad
    th2 = th1 + knee_rad
    phi = th2 + ankle_rad
    x = thigh_length_m * math.sin(th1) + shin_length_m * math.sin(th2)
    z = thigh_length_m * math.cos(th1) + shin_length_m * math.cos(th2)
    return x, z, phi, th1, th2, 0.0


@numba.njit(cache=True)
def stance_jacobian_into(
    pitch_rad: float,
    hip_rad: float,
    knee_rad: float,
    thigh_length_m: float,
    shin_length_m: float,
    out: np.ndarray,
) -> None:
    """Write ``J = d(x, z, pitch) / d(ankle, knee, hip)`` of the stance leg into ``out`` (3, 3)."""
    th1 = pitch_rad + hip_rad
    th2 = th1 + knee_rad
    c1 = thigh_length_m * math.cos(th1)
    s1 = thigh_length_m * math.sin(th1)
    c2 = shin_length_m * math.cos(th2)
    s2 = shin_length_m * math.sin(th2)
    out[0, 0] = -(c1 + c2)
    out[0, 1] = -c1
    out[0, 2] = 0.0
    out[1, 0] = s1 + s2
    out[1, 1] = s1
    out[1, 2] = 0.0
    out[2, 0] = -1.0
    out[2, 1] = -1.0
    out[2, 2] = -1.0


def stance_jacobian(
    pitch_rad: float,
    hip_rad: float,
    knee_rad: float,
    thigh_length_m: float,
    shin_length_m: float,
) -> np.ndarray:
    """The stance-leg Jacobian ``d(x, z, pitch) / d(ankle, knee, hip)``, shape (3, 3).

    The ankle angle does not enter: with the foot held still, only the link angles matter.
    """
    out = np.empty((3, 3))
    stance_jacobian_into(pitch_rad, hip_rad, knee_rad, thigh_length_m, shin_length_m, out)
    return out


@numba.njit(cache=True)
def stance_torques(
    pitch_rad: float,
    hip_rad: float,
    knee_rad: float,
    thigh_length_m: float,
    shin_length_m: float,
    fx_n: float,
    fz_n: float,
    my_nm: float,
) -> tuple[float, float, float]:
    """``tau = J^T F``: the (ankle, knee, hip) torques (N m) that put ``F`` on the body at the hip.

    ``F = (fx_n, fz_n, my_nm)``: force (N) and pitch moment (N m, about +y) on the body, relative
    to the stance foot.
    """
    th1 = pitch_rad + hip_rad
    th2 = th1 + knee_rad
    c1 = thigh_length_m * math.cos(th1)
    s1 = thigh_length_m * math.sin(th1)
    c2 = shin_length_m * math.cos(th2)
    s2 = shin_length_m * math.sin(th2)
    tau_ankle = -(c1 + c2) * fx_n + (s1 + s2) * fz_n - my_nm
    tau_knee = -c1 * fx_n + s1 * fz_n - my_nm
    tau_hip = -my_nm
    return tau_ankle, tau_knee, tau_hip


@numba.njit(cache=True)
def horizontal_force_for_ankle_torque(
    pitch_rad: float,
    hip_rad: float,
    knee_rad: float,
    thigh_length_m: float,
    shin_length_m: float,
    fz_n: float,
    my_nm: float,
    tau_ankle_nm: float,
) -> float:
    """The ``F_x`` (N) that, with ``F_z`` and ``M_y``, gives the ankle row of ``J^T F`` = ``tau``.

    In single support the ankle torque is bounded by the foot (centre of pressure), so the
    controller commands ``F_z`` and ``M_y`` and lets the horizontal force follow from the ankle.
    """
    th1 = pitch_rad + hip_rad
    th2 = th1 + knee_rad
    x = thigh_length_m * math.sin(th1) + shin_length_m * math.sin(th2)
    z = thigh_length_m * math.cos(th1) + shin_length_m * math.cos(th2)
    return (x * fz_n - my_nm - tau_ankle_nm) / z


@numba.njit(cache=True)
def two_link_ik(
    x_m: float,
    z_m: float,
    pitch_rad: float,
    thigh_length_m: float,
    shin_length_m: float,
) -> tuple[float, float, float]:
    """Joint angles that put the ankle at ``(x_m, z_m)`` relative to the hip, foot level.

    ``z_m`` is negative (the ankle below the hip). The knee bends the natural way (``k >= 0``);
    an unreachable point is pulled onto the boundary of the workspace (straight knee).

    Returns
    -------
    hip_rad, knee_rad, ankle_rad : tuple of float
        With the measured body pitch, they give the foot angle ``phi = 0``.
    """
    r2 = x_m * x_m + z_m * z_m
    l1 = thigh_length_m
    l2 = shin_length_m
    cos_k = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    if cos_k > 1.0:
        cos_k = 1.0
    elif cos_k < -1.0:
        cos_k = -1.0
    knee = math.acos(cos_k)
    # The ankle direction from the hip, as an absolute angle from the downward vertical
    # (positive backward): ankle - hip = -r (sin g, cos g).
    gamma = math.atan2(-x_m, -z_m)
    # The thigh leads the hip-ankle line by the angle the bent knee opens at the hip.
    alpha = math.atan2(l2 * math.sin(knee), l1 + l2 * math.cos(knee))
    th1 = gamma - alpha
    hip = th1 - pitch_rad
    ankle = -(th1 + knee)
    return hip, knee, ankle
