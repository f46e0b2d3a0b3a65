"""Kinematics of a Pinocchio tree in Numba: placements, contact-point states, J^T f, integration.

Pinocchio computes the articulated-body dynamics (``pin.aba``); everything else a physics step needs
is here, in small compiled kernels, so that one step is one Numba call and one ``pin.aba`` call
instead of dozens of Python-level calls (reading one ``data.oMf[i].translation`` from Python costs
about as much as this whole module's work for a step).

:class:`TreeArrays` flattens a ``pinocchio.Model`` into arrays. Joint codes: 0 free flyer,
1-3 revolute about x, y, z, 4-6 prismatic along x, y, z. The free flyer follows Pinocchio: q holds
the translation and the quaternion (x, y, z, w); v holds the linear and angular velocity of the
base, both expressed in the base frame.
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
    """A Pinocchio model's tree as arrays (index 0 is the universe).

    Attributes
    ----------
    joint_type : numpy.ndarray
        Shape (nj,), int64 joint codes (see module docstring); -1 for the universe.
    parent : numpy.ndarray
        Shape (nj,), int64 parent joint.
    idx_q, idx_v : numpy.ndarray
        Shape (nj,), int64 first index of each joint in q and v.
    placement_rotation : numpy.ndarray
        Shape (nj, 3, 3), rotation of each joint frame in its parent's at q = 0.
    placement_translation : numpy.ndarray
        Shape (nj, 3), translation of each joint frame in its parent's (m).
    """

    joint_type: np.ndarray
    parent: np.ndarray
    idx_q: np.ndarray
    idx_v: np.ndarray
    placement_rotation: np.ndarray
    placement_translation: np.ndarray

    @classmethod
    def from_model(cls, model: pin.Model) -> TreeArrays:
        """Flatten ``model``; only free-flyer, revolute and prismatic joints along axes."""
        nj = model.njoints
        jtype = np.full(nj, -1, dtype=np.int64)
        for j in range(1, nj):
            short = model.joints[j].shortname()
            if short == "JointModelFreeFlyer":
                jtype[j] = FREE_FLYER
            elif short in _REVOLUTE:
                jtype[j] = _REVOLUTE[short]
            elif short in _PRISMATIC:
                jtype[j] = _PRISMATIC[short]
            else:
                raise ValueError(f"joint {model.names[j]!r} of type {short} is not supported")
        return cls(
            joint_type=jtype,
            parent=np.array(model.parents, dtype=np.int64),
            idx_q=np.array([max(model.joints[j].idx_q, 0) for j in range(nj)], dtype=np.int64),
            idx_v=np.array([max(model.joints[j].idx_v, 0) for j in range(nj)], dtype=np.int64),
            placement_rotation=np.array([m.rotation for m in model.jointPlacements]),
            placement_translation=np.array([m.translation for m in model.jointPlacements]),
        )


@numba.njit(cache=True, inline="always")
def _axis_rotation(axis: int, angle: float, out: np.ndarray) -> None:
    """Rotation by ``angle`` about x (0), y (1) or z (2), written into ``out`` (3x3)."""
    c = math.cos(angle)
    s = math.sin(angle)
    out[:, :] = 0.0
    if axis == 0:
        out[0, 0] = 1.0
        out[1, 1] = c
        out[1, 2] = -s
        out[2, 1] = s
        out[2, 2] = c
    elif axis == 1:
        out[0, 0] = c
        out[0, 2] = s
        out[1, 1] = 1.0
        out[2, 0] = -s
        out[2, 2] = c
    else:
        out[0, 0] = c
        out[0, 1] = -s
        out[1, 0] = s
        out[1, 1] = c
        out[2, 2] = 1.0


@numba.njit(cache=True, inline="always")
def quaternion_to_rotation(qx: float, qy: float, qz: float, qw: float, out: np.ndarray) -> None:
    """Rotation matrix of the unit quaternion (x, y, z, w), into ``out`` (3x3)."""
    out[0, 0] = 1.0 - 2.0 * (qy * qy + qz * qz)
    out[0, 1] = 2.0 * (qx * qy - qz * qw)
    out[0, 2] = 2.0 * (qx * qz + qy * qw)
    out[1, 0] = 2.0 * (qx * qy + qz * qw)
    out[1, 1] = 1.0 - 2.0 * (qx * qx + qz * qz)
    out[1, 2] = 2.0 * (qy * qz - qx * qw)
    out[2, 0] = 2.0 * (qx * qz - qy * qw)
    out[2, 1] = 2.0 * (qy * qz + qx * qw)
    out[2, 2] = 1.0 - 2.0 * (qx * qx + qy * qy)


@numba.njit(cache=True)
def forward_kinematics(
    q: np.ndarray,
    joint_type: np.ndarray,
    parent: np.ndarray,
    idx_q: np.ndarray,
    placement_rotation: np.ndarray,
    placement_translation: np.ndarray,
    oR: np.ndarray,
    op: np.ndarray,
) -> None:
    """World placement of every joint frame: rotations ``oR`` (nj,3,3), origins ``op`` (nj,3)."""
    nj = joint_type.shape[0]
    oR[0, :, :] = 0.0
    for i in range(3):
        oR[0, i, i] = 1.0
    op[0, :] = 0.0
    Rj = np.empty((3, 3))
    Rpre = np.empty((3, 3))
    for j in range(1, nj):
        par = parent[j]
        # Frame of the joint before its motion: parent placement times the fixed placement.
        for r in range(3):
            acc = op[par, r]
            for c in range(3):
                acc += oR[par, r, c] * placement_translation[j, c]
                s = 0.0
                for k in range(3):
                    s += oR[par, r, k] * placement_rotation[j, k, c]
                Rpre[r, c] = s
            op[j, r] = acc
        jt = joint_type[j]
        iq = idx_q[j]
        if jt >= 4:
            axis = jt - 4
            for r in range(3):
                op[j, r] += Rpre[r, axis] * q[iq]
                for c in range(3):
                    oR[j, r, c] = Rpre[r, c]
            continue
        if jt == FREE_FLYER:
            for r in range(3):
                op[j, r] += Rpre[r, 0] * q[iq] + Rpre[r, 1] * q[iq + 1] + Rpre[r, 2] * q[iq + 2]
            quaternion_to_rotation(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6], Rj)
        else:
            _axis_rotation(jt - 1, q[iq], Rj)
        for r in range(3):
            for c in range(3):
                s = 0.0
                for k in range(3):
                    s += Rpre[r, k] * Rj[k, c]
                oR[j, r, c] = s


@numba.njit(cache=True)
def point_velocity(
    joint: int,
    p: np.ndarray,
    v: np.ndarray,
    joint_type: np.ndarray,
    parent: np.ndarray,
    idx_v: np.ndarray,
    oR: np.ndarray,
    op: np.ndarray,
    out: np.ndarray,
) -> None:
    """World velocity ``out`` of the world point ``p`` fixed to ``joint``: the sum of J_k v_k."""
    out[:] = 0.0
    j = joint
    while j > 0:
        jt = joint_type[j]
        iv = idx_v[j]
        rx = p[0] - op[j, 0]
        ry = p[1] - op[j, 1]
        rz = p[2] - op[j, 2]
        if jt >= 4:
            for r in range(3):
                out[r] += oR[j, r, jt - 4] * v[iv]
        elif jt == FREE_FLYER:
            wx = 0.0
            wy = 0.0
            wz = 0.0
            for r in range(3):
                out[r] += oR[j, r, 0] * v[iv] + oR[j, r, 1] * v[iv + 1] + oR[j, r, 2] * v[iv + 2]
            wx = oR[j, 0, 0] * v[iv + 3] + oR[j, 0, 1] * v[iv + 4] + oR[j, 0, 2] * v[iv + 5]
            wy = oR[j, 1, 0] * v[iv + 3] + oR[j, 1, 1] * v[iv + 4] + oR[j, 1, 2] * v[iv + 5]
            wz = oR[j, 2, 0] * v[iv + 3] + oR[j, 2, 1] * v[iv + 4] + oR[j, 2, 2] * v[iv + 5]
            out[0] += wy * rz - wz * ry
            out[1] += wz * rx - wx * rz
            out[2] += wx * ry - wy * rx
        else:
            a = jt - 1
            wx = oR[j, 0, a] * v[iv]
            wy = oR[j, 1, a] * v[iv]
            wz = oR[j, 2, a] * v[iv]
            out[0] += wy * rz - wz * ry
            out[1] += wz * rx - wx * rz
            out[2] += wx * ry - wy * rx
        j = parent[j]


@numba.njit(cache=True)
def add_point_force(
    joint: int,
    p: np.ndarray,
    f: np.ndarray,
    joint_type: np.ndarray,
    parent: np.ndarray,
    idx_v: np.ndarray,
    oR: np.ndarray,
    op: np.ndarray,
    tau: np.ndarray,
) -> None:
    """Add J(p)^T f to ``tau``: the generalized force of world force ``f`` at ``p`` on ``joint``."""
    j = joint
    while j > 0:
        jt = joint_type[j]
        iv = idx_v[j]
        rx = p[0] - op[j, 0]
        ry = p[1] - op[j, 1]
        rz = p[2] - op[j, 2]
        mx = ry * f[2] - rz * f[1]
        my = rz * f[0] - rx * f[2]
        mz = rx * f[1] - ry * f[0]
        if jt >= 4:
            a = jt - 4
            tau[iv] += oR[j, 0, a] * f[0] + oR[j, 1, a] * f[1] + oR[j, 2, a] * f[2]
        elif jt == FREE_FLYER:
            for c in range(3):
                tau[iv + c] += oR[j, 0, c] * f[0] + oR[j, 1, c] * f[1] + oR[j, 2, c] * f[2]
                tau[iv + 3 + c] += oR[j, 0, c] * mx + oR[j, 1, c] * my + oR[j, 2, c] * mz
        else:
            a = jt - 1
            tau[iv] += oR[j, 0, a] * mx + oR[j, 1, a] * my + oR[j, 2, a] * mz
        j = parent[j]


@numba.njit(cache=True)
def integrate(
    q: np.ndarray,
    v: np.ndarray,
    dt: float,
    joint_type: np.ndarray,
    idx_q: np.ndarray,
    idx_v: np.ndarray,
) -> None:
    """q <- q (+) v dt in place, as ``pin.integrate``: exp on SE(3) for a free flyer."""
    nj = joint_type.shape[0]
    for j in range(1, nj):
        iq = idx_q[j]
        iv = idx_v[j]
        if joint_type[j] != FREE_FLYER:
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
        R = np.empty((3, 3))
        quaternion_to_rotation(qx, qy, qz, qw, R)
        q[iq] += R[0, 0] * px + R[0, 1] * py + R[0, 2] * pz
        q[iq + 1] += R[1, 0] * px + R[1, 1] * py + R[1, 2] * pz
        q[iq + 2] += R[2, 0] * px + R[2, 1] * py + R[2, 2] * pz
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
