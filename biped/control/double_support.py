"""Sharing one virtual wrench between two stance legs.

In double support the body wrench ``F = (F_x, F_z, M_y)`` can be produced by many pairs of leg
wrenches ``F_L + F_R = F``. Each leg's ankle torque is ``c_i . F_i`` with ``c_i`` the ankle column
of its Jacobian, ``c = (-z, x, -1)`` (hip relative to ankle). We choose the pair whose ankle
torques come closest to wanted values ``tau_i*`` (zero keeps each centre of pressure under its
ankle), staying near the weighted split ``w_i F`` only as a tie-break::

    minimise  sum_i (c_i . F_i - tau_i*)^2 + eps sum_i |F_i - w_i F|^2   s.t.  F_L + F_R = F

With ``F_L = w_L F + d`` and ``F_R = w_R F - d`` the optimum solves the 3x3 system

    (c_L c_L^T + c_R c_R^T + 2 eps I) d = -c_L e_L + c_R e_R,    e_i = c_i . (w_i F) - tau_i*

When the legs are parallel (``c_L = c_R``) only the sum of the ankle torques is set by ``F``; the
solution then shares the error equally. :func:`split_wrench_spatial` is the same for a 3D biped's
6D wrench and two ankle joints per leg.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def split_wrench(
    cl0: float,
    cl1: float,
    cl2: float,
    cr0: float,
    cr1: float,
    cr2: float,
    fx: float,
    fz: float,
    my: float,
    weight_left: float,
    tau_left_nm: float,
    tau_right_nm: float,
    eps: float,
) -> tuple[float, float, float]:
    """The left leg's share ``F_L`` of the body wrench ``(fx, fz, my)``; ``F_R = F - F_L``.

    ``cl*``, ``cr*`` are the ankle columns of the two legs' Jacobians, ``weight_left`` in [0, 1]
    the tie-break split, ``tau_*_nm`` the wanted ankle torques and ``eps`` the tie-break weight
    (m^2: the system mixes metres and radians).
    """
    wl = weight_left
    wr = 1.0 - weight_left
    el = wl * (cl0 * fx + cl1 * fz + cl2 * my) - tau_left_nm
    er = wr * (cr0 * fx + cr1 * fz + cr2 * my) - tau_right_nm
    b0 = -cl0 * el + cr0 * er
    b1 = -cl1 * el + cr1 * er
    b2 = -cl2 * el + cr2 * er
    e2 = 2.0 * eps
    a00 = cl0 * cl0 + cr0 * cr0 + e2
    a01 = cl0 * cl1 + cr0 * cr1
    a02 = cl0 * cl2 + cr0 * cr2
    a11 = cl1 * cl1 + cr1 * cr1 + e2
    a12 = cl1 * cl2 + cr1 * cr2
    a22 = cl2 * cl2 + cr2 * cr2 + e2
    # Symmetric 3x3 solve by cofactors.
    m00 = a11 * a22 - a12 * a12
    m01 = a02 * a12 - a01 * a22
    m02 = a01 * a12 - a02 * a11
    m11 = a00 * a22 - a02 * a02
    m12 = a01 * a02 - a00 * a12
    m22 = a00 * a11 - a01 * a01
    det = a00 * m00 + a01 * m01 + a02 * m02
    d0 = (m00 * b0 + m01 * b1 + m02 * b2) / det
    d1 = (m01 * b0 + m11 * b1 + m12 * b2) / det
    d2 = (m02 * b0 + m12 * b1 + m22 * b2) / det
    return wl * fx + d0, wl * fz + d1, wl * my + d2


@numba.njit(cache=True)
def split_wrench_spatial(
    C_left: np.ndarray,
    C_right: np.ndarray,
    wrench: np.ndarray,
    weight_left: float,
    tau_left_nm: np.ndarray,
    tau_right_nm: np.ndarray,
    eps: float,
) -> np.ndarray:
    """The left leg's share ``W_L`` (6,) of the body wrench; ``W_R = W - W_L``.

    ``C_*`` (2, 6) are the rows of ``J^T`` of each leg's two ankle joints. As in the planar
    :func:`~biped.control.double_support.split_wrench`, the pair is chosen whose ankle torques
    come closest to the wanted ``tau_*`` (2,), near the split ``w_L W`` only as a tie-break::

        minimise  sum_i |C_i W_i - tau_i|^2 + eps sum_i |W_i - w_i W|^2   s.t.  W_L + W_R = W

    With ``W_L = w_L W + d`` the optimum solves
    ``(C_L^T C_L + C_R^T C_R + 2 eps I) d = -C_L^T e_L + C_R^T e_R``,
    ``e_i = C_i (w_i W) - tau_i``.
    """
    wl = weight_left
    wr = 1.0 - weight_left
    el = wl * (C_left @ wrench) - tau_left_nm
    er = wr * (C_right @ wrench) - tau_right_nm
    A = C_left.T @ C_left + C_right.T @ C_right + 2.0 * eps * np.eye(6)
    b = -(C_left.T @ el) + C_right.T @ er
    return wl * wrench + np.linalg.solve(A, b)
