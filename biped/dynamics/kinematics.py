"""Kinematics of a Pinocchio tree in Numba: placements, contact-point states, J^T f, integration.

Pinocchio computes the articulated-body dynamics (``pin.aba``); everything else a physics step needs
is here, in small compiled kernels, so that one step is one Numba call and one ``pin.aba`` call
instead of dozens of Python-level calls (reading one ``data.oMf[i].translation`` from Python costs
about as much as this whole module's work for a step).

:class:`TreeArrays` flattens a ``pinocchio.Model`` into arrays. Joint codes: 0 free flyer,
1-3 revolute about x, y, z, 4-6 prismatic along x, y, z. The free flyer follows Pinocchio: q holds
the translation and the quaternion (x, y, z, w); v holds the linear and angular velocity of the
base, both expressed in the base frame.

Kernels take few, grouped, flat arrays (each array a Numba call receives costs tens of
nanoseconds, and a reshape inside a kernel about a hundred, as much as the physics of a step):
``joints`` holds rows of 4 ints (type, parent, idx_q, idx_v), row j at ``4 j``; ``placements``
rows of 12 floats (rotation row-major, then translation) of each joint frame in its parent at
q = 0, row j at ``12 j``; ``poses`` the same layout for the world placements the forward
kinematics writes. :class:`TreeArrays` keeps them 2-D; pass ``.ravel()`` views.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
import pinocchio as pin

FREE_FLYER = 0
_REVOLUTE = {"JointModelRX": 1, "JointModelRY": 2, "JointModelRZ": 3}
_PRISMATIC = {"JointModelPX": 4, "JointModelPY": 5, "JointModelPZ": 6}


@dataclass(frozen=True)
class TreeArrays:
    """A Pinocchio model's tree as two arrays (row 0 is the universe).

    Attributes
    ----------
    joints : numpy.ndarray
        Shape (nj, 4), int64 rows (joint code, parent, idx_q, idx_v); code -1 for the universe.
    placements : numpy.ndarray
        Shape (nj, 12), rows (R00 R01 R02 R10 ... R22, tx, ty, tz): each joint frame in its
        parent's frame at q = 0 (m).
    """

    joints: np.ndarray
    placements: np.ndarray

    @classmethod
    def from_model(cls, model: pin.Model) -> TreeArrays:
        """Flatten ``model``; only free-flyer, revolute and prismatic joints along axes."""
        nj = model.njoints
        joints = np.zeros((nj, 4), dtype=np.int64)
        joints[0, 0] = -1
        placements = np.zeros((nj, 12))
        for j in range(nj):
            placement = model.jointPlacements[j]
            placements[j, :9] = placement.rotation.ravel()
            placements[j, 9:] = placement.translation
            if j == 0:
                continue
            short = model.joints[j].shortname()
            if short == "JointModelFreeFlyer":
                code = FREE_FLYER
            elif short in _REVOLUTE:
                code = _REVOLUTE[short]
            elif short in _PRISMATIC:
                code = _PRISMATIC[short]
            else:
                raise ValueError(f"joint {model.names[j]!r} of type {short} is not supported")
            joints[j] = (code, model.parents[j], model.joints[j].idx_q, model.joints[j].idx_v)
        return cls(joints=joints, placements=placements)


@numba.njit(cache=True, inline="always")
def _axis_rotation(axis: int, angle: float):
    """Rotation by ``angle`` about x (0), y (1) or z (2), row-major, as a 9-tuple."""
    c = math.cos(angle)
    s = math.sin(angle)
    if axis == 0:
        return (1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
    if axis == 1:
        return (c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
    return (c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)


@numba.njit(cache=True, inline="always")
def quaternion_to_rotation(qx: float, qy: float, qz: float, qw: float):
    """Rotation matrix of the unit quaternion (x, y, z, w), row-major, as a 9-tuple."""
    return (
        1.0 - 2.0 * (qy * qy + qz * qz),
        2.0 * (qx * qy - qz * qw),
        2.0 * (qx * qz + qy * qw),
        2.0 * (qx * qy + qz * qw),
        1.0 - 2.0 * (qx * qx + qz * qz),
        2.0 * (qy * qz - qx * qw),
        2.0 * (qx * qz - qy * qw),
        2.0 * (qy * qz + qx * qw),
        1.0 - 2.0 * (qx * qx + qy * qy),
    )


@numba.njit(cache=True, inline="always")
def _product(a, b):
    """The row-major 3x3 product a b of two 9-tuples, each entry summed from 0.0 over k."""
    return (
        0.0 + a[0] * b[0] + a[1] * b[3] + a[2] * b[6],
        0.0 + a[0] * b[1] + a[1] * b[4] + a[2] * b[7],
        0.0 + a[0] * b[2] + a[1] * b[5] + a[2] * b[8],
        0.0 + a[3] * b[0] + a[4] * b[3] + a[5] * b[6],
        0.0 + a[3] * b[1] + a[4] * b[4] + a[5] * b[7],
        0.0 + a[3] * b[2] + a[4] * b[5] + a[5] * b[8],
        0.0 + a[6] * b[0] + a[7] * b[3] + a[8] * b[6],
        0.0 + a[6] * b[1] + a[7] * b[4] + a[8] * b[7],
        0.0 + a[6] * b[2] + a[7] * b[5] + a[8] * b[8],
    )


@numba.njit(cache=True)
def forward_kinematics(
    q: np.ndarray, joints: np.ndarray, placements: np.ndarray, poses: np.ndarray
) -> None:
    """World placement of every joint frame into ``poses`` (flat rows of 12).

    Each frame's rotation and origin are built in local variables, the parent's pose read once:
    written through a scratch array, every store made the compiler reload what it might alias
    (a third of the time or more). The sums run in the same order as before, so the results are
    the same to the last bit.
    """
    nj = joints.shape[0] // 4
    for i in range(12):
        poses[i] = 0.0
    poses[0] = 1.0
    poses[4] = 1.0
    poses[8] = 1.0
    for j in range(1, nj):
        par = 12 * joints[4 * j + 1]
        pl = 12 * j
        parent = (
            poses[par], poses[par + 1], poses[par + 2], poses[par + 3], poses[par + 4],
            poses[par + 5], poses[par + 6], poses[par + 7], poses[par + 8],
        )  # fmt: skip
        fixed = (
            placements[pl], placements[pl + 1], placements[pl + 2], placements[pl + 3],
            placements[pl + 4], placements[pl + 5], placements[pl + 6], placements[pl + 7],
            placements[pl + 8],
        )  # fmt: skip
        px, py, pz = placements[pl + 9], placements[pl + 10], placements[pl + 11]
        # The joint frame before its motion: parent pose times the fixed placement.
        tx = poses[par + 9] + parent[0] * px + parent[1] * py + parent[2] * pz
        ty = poses[par + 10] + parent[3] * px + parent[4] * py + parent[5] * pz
        tz = poses[par + 11] + parent[6] * px + parent[7] * py + parent[8] * pz
        before = _product(parent, fixed)
        jt = joints[4 * j]
        iq = joints[4 * j + 2]
        if jt >= 4:
            a = jt - 4
            rotation = before
            tx += before[a] * q[iq]
            ty += before[3 + a] * q[iq]
            tz += before[6 + a] * q[iq]
        elif jt == FREE_FLYER:
            tx += before[0] * q[iq] + before[1] * q[iq + 1] + before[2] * q[iq + 2]
            ty += before[3] * q[iq] + before[4] * q[iq + 1] + before[5] * q[iq + 2]
            tz += before[6] * q[iq] + before[7] * q[iq + 1] + before[8] * q[iq + 2]
            motion = quaternion_to_rotation(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6])
            rotation = _product(before, motion)
        else:
            rotation = _product(before, _axis_rotation(jt - 1, q[iq]))
        for i in range(9):
            poses[pl + i] = rotation[i]
        poses[pl + 9] = tx
        poses[pl + 10] = ty
        poses[pl + 11] = tz


@numba.njit(cache=True)
def point_velocity(
    joint: int,
    px: float,
    py: float,
    pz: float,
    v: np.ndarray,
    joints: np.ndarray,
    poses: np.ndarray,
) -> tuple[float, float, float]:
    """World velocity of the world point (px, py, pz) fixed to ``joint``: the sum of J_k v_k."""
    ox = 0.0
    oy = 0.0
    oz = 0.0
    j = joint
    while j > 0:
        jt = joints[4 * j]
        iv = joints[4 * j + 3]
        P = 12 * j
        rx = px - poses[P + 9]
        ry = py - poses[P + 10]
        rz = pz - poses[P + 11]
        if jt >= 4:
            a = P + jt - 4
            ox += poses[a] * v[iv]
            oy += poses[a + 3] * v[iv]
            oz += poses[a + 6] * v[iv]
            j = joints[4 * j + 1]
            continue
        if jt == FREE_FLYER:
            for c in range(3):
                ox += poses[P + c] * v[iv + c]
                oy += poses[P + 3 + c] * v[iv + c]
                oz += poses[P + 6 + c] * v[iv + c]
            wx = poses[P] * v[iv + 3] + poses[P + 1] * v[iv + 4] + poses[P + 2] * v[iv + 5]
            wy = poses[P + 3] * v[iv + 3] + poses[P + 4] * v[iv + 4] + poses[P + 5] * v[iv + 5]
            wz = poses[P + 6] * v[iv + 3] + poses[P + 7] * v[iv + 4] + poses[P + 8] * v[iv + 5]
        else:
            a = P + jt - 1
            wx = poses[a] * v[iv]
            wy = poses[a + 3] * v[iv]
            wz = poses[a + 6] * v[iv]
        ox += wy * rz - wz * ry
        oy += wz * rx - wx * rz
        oz += wx * ry - wy * rx
        j = joints[4 * j + 1]
    return ox, oy, oz


@numba.njit(cache=True)
def add_point_force(
    joint: int,
    px: float,
    py: float,
    pz: float,
    fx: float,
    fy: float,
    fz: float,
    joints: np.ndarray,
    poses: np.ndarray,
    tau: np.ndarray,
) -> None:
    """Add J(p)^T f to ``tau``: the generalized force of world force ``f`` at ``p`` on ``joint``."""
    j = joint
    while j > 0:
        jt = joints[4 * j]
        iv = joints[4 * j + 3]
        P = 12 * j
        rx = px - poses[P + 9]
        ry = py - poses[P + 10]
        rz = pz - poses[P + 11]
        mx = ry * fz - rz * fy
        my = rz * fx - rx * fz
        mz = rx * fy - ry * fx
        if jt >= 4:
            a = P + jt - 4
            tau[iv] += poses[a] * fx + poses[a + 3] * fy + poses[a + 6] * fz
        elif jt == FREE_FLYER:
            for c in range(3):
                tau[iv + c] += poses[P + c] * fx + poses[P + 3 + c] * fy + poses[P + 6 + c] * fz
                tau[iv + 3 + c] += poses[P + c] * mx + poses[P + 3 + c] * my + poses[P + 6 + c] * mz
        else:
            a = P + jt - 1
            tau[iv] += poses[a] * mx + poses[a + 3] * my + poses[a + 6] * mz
        j = joints[4 * j + 1]


@numba.njit(cache=True)
def integrate(q: np.ndarray, v: np.ndarray, dt: float, joints: np.ndarray) -> None:
    """q <- q (+) v dt in place, as ``pin.integrate``: exp on SE(3) for a free flyer."""
    nj = joints.shape[0] // 4
    for j in range(1, nj):
        iq = joints[4 * j + 2]
        iv = joints[4 * j + 3]
        if joints[4 * j] != FREE_FLYER:
            q[iq] += v[iv] * dt
            continue
        # Body twist nu = v dt, M <- M exp6(nu): translation += R V(w) u, rotation <- R exp3(w).
        ux = v[iv] * dt
        uy = v[iv + 1] * dt
        uz = v[iv + 2] * dt
        wx = v[iv + 3] * dt
        wy = v[iv + 4] * dt
        wz = v[iv + 5] * dt
        th2 = wx * wx + wy * wy + wz * wz
        th = math.sqrt(th2)
        if th < 1e-4:
            a = 0.5 - th2 / 24.0
            b = 1.0 / 6.0 - th2 / 120.0
            half_sinc = 0.5 - th2 / 48.0
            half_cos = 1.0 - th2 / 8.0
        else:
            a = (1.0 - math.cos(th)) / th2
            b = (th - math.sin(th)) / (th2 * th)
            half_sinc = math.sin(0.5 * th) / th
            half_cos = math.cos(0.5 * th)
        # V u = u + a (w x u) + b (w x (w x u))
        cx = wy * uz - wz * uy
        cy = wz * ux - wx * uz
        cz = wx * uy - wy * ux
        ccx = wy * cz - wz * cy
        ccy = wz * cx - wx * cz
        ccz = wx * cy - wy * cx
        px = ux + a * cx + b * ccx
        py = uy + a * cy + b * ccy
        pz = uz + a * cz + b * ccz
        qx = q[iq + 3]
        qy = q[iq + 4]
        qz = q[iq + 5]
        qw = q[iq + 6]
        # Rotate the translation increment by R(q): p + 2 w (qv x p) + 2 qv x (qv x p).
        tx = 2.0 * (qy * pz - qz * py)
        ty = 2.0 * (qz * px - qx * pz)
        tz = 2.0 * (qx * py - qy * px)
        q[iq] += px + qw * tx + (qy * tz - qz * ty)
        q[iq + 1] += py + qw * ty + (qz * tx - qx * tz)
        q[iq + 2] += pz + qw * tz + (qx * ty - qy * tx)
        # Quaternion product q * dq, dq = (sin(th/2) w/th, cos(th/2)).
        dx = half_sinc * wx
        dy = half_sinc * wy
        dz = half_sinc * wz
        dw = half_cos
        nx = qw * dx + qx * dw + qy * dz - qz * dy
        ny = qw * dy - qx * dz + qy * dw + qz * dx
        nz = qw * dz + qx * dy - qy * dx + qz * dw
        nw = qw * dw - qx * dx - qy * dy - qz * dz
        norm = math.sqrt(nx * nx + ny * ny + nz * nz + nw * nw)
        q[iq + 3] = nx / norm
        q[iq + 4] = ny / norm
        q[iq + 5] = nz / norm
        q[iq + 6] = nw / norm
