"""The articulated-body algorithm (ABA) in Numba, for the trees :class:`TreeArrays` describes.

``pin.aba`` from Python costs about 1 us of call overhead besides its arithmetic, and a batch of
robots through ``pin.abaInParallel`` still returns to Python once per physics step. Computed
here, a whole control period of N robots (actuators, ABA, contact, integration) is one Numba
call. The algorithm is Featherstone's, as Pinocchio runs it in the LOCAL convention (each
quantity in its joint's frame, gravity as the root's acceleration): the same sums in another
order, so the accelerations agree with ``pin.aba`` to round-off (about 1e-14 relative), not bit
for bit (``tests/dynamics/test_aba_kernel.py``).

Joints: those of :mod:`biped.dynamics.kinematics` (revolute and prismatic along a frame axis,
whose motion subspace is one column of the identity, and a free flyer at the root, whose
subspace is the identity: none has a bias acceleration). Spatial vectors are Pinocchio's:
motion (linear, angular), force (force, moment).

A tree planar in x-z (Spring Flamingo) gets :func:`planar_aba`, the same algorithm on 3-vectors
and 3x3 inertias, about a quarter of the work; :func:`tree_aba` picks by the constants
(:func:`tree_constants`).

Arrays: ``dyn`` holds the model's constants (:func:`dynamics_constants`): the root's
acceleration (minus gravity, 3) and each joint's spatial inertia as a row-major 6x6 in its
frame (nj rows of 36). ``scratch`` (:func:`scratch_size`) is overwritten by every call.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import pinocchio as pin

from biped.dynamics.kinematics import (
    FREE_FLYER,
    _axis_rotation,
    _product,
    quaternion_to_rotation,
)

# Columns of a joint's block of the scratch array.
_M = 0  # the joint's placement in its parent, rotation row-major (9) then translation (3)
_V = 12  # spatial velocity (6)
_C = 18  # bias acceleration v x vJ (6)
_IA = 24  # articulated inertia, row-major 6x6 (36)
_PA = 60  # articulated bias force (6)
_A = 66  # spatial acceleration (6)
_U = 72  # IA S (6) of a one-dof joint
_D = 78  # 1 / (S^T IA S) of a one-dof joint
_UU = 79  # tau - S^T pA (6 for a free flyer, 1 for one dof)
_WIDTH = 85
_WORK = 42  # the free flyer's solve: the result (6) and the Cholesky factor (36)


def scratch_size(n_joints: int) -> int:
    """Floats of the ``scratch`` array :func:`aba` needs for a tree of ``n_joints`` joints."""
    return n_joints * _WIDTH + _WORK


def dynamics_constants(model: pin.Model) -> np.ndarray:
    """``dyn`` of ``model``: minus its gravity (3), then each joint's spatial inertia (6x6, in
    its frame) row-major.

    Raises
    ------
    ValueError
        If a free flyer is not a child of the universe (:func:`aba` handles it only as a root).
    """
    for j in range(1, model.njoints):
        if model.joints[j].shortname() == "JointModelFreeFlyer" and model.parents[j] != 0:
            raise ValueError(f"joint {model.names[j]!r}: a free flyer must be the root")
    rows = [-np.asarray(model.gravity.linear, dtype=float)]
    for j in range(model.njoints):
        rows.append(np.asarray(model.inertias[j].matrix(), dtype=float).ravel())
    return np.concatenate(rows)


@numba.njit(cache=True, inline="always")
def _act_inv(s: np.ndarray, m: int, src: np.ndarray, a: int, dst: np.ndarray, d: int) -> None:
    """dst[d:d+6] = M^-1 src[a:a+6] for the motion src, M = (R, p) at s[m:m+12]: the
    parent's motion in the child's frame, w' = R^T w, v' = R^T (v - p x w)."""
    px = s[m + 9]
    py = s[m + 10]
    pz = s[m + 11]
    vx = src[a]
    vy = src[a + 1]
    vz = src[a + 2]
    wx = src[a + 3]
    wy = src[a + 4]
    wz = src[a + 5]
    ux = vx - (py * wz - pz * wy)
    uy = vy - (pz * wx - px * wz)
    uz = vz - (px * wy - py * wx)
    for i in range(3):
        dst[d + i] = s[m + i] * ux + s[m + 3 + i] * uy + s[m + 6 + i] * uz
        dst[d + 3 + i] = s[m + i] * wx + s[m + 3 + i] * wy + s[m + 6 + i] * wz


@numba.njit(cache=True)
def aba(
    q: np.ndarray,
    v: np.ndarray,
    tau: np.ndarray,
    joints: np.ndarray,
    placements: np.ndarray,
    dyn: np.ndarray,
    s: np.ndarray,
    ddq: np.ndarray,
) -> None:
    """ddq = ABA(q, v, tau) of the tree (``joints``, ``placements`` as in
    :mod:`biped.dynamics.kinematics`, flat), the model constants ``dyn`` and the ``scratch`` s."""
    nj = joints.shape[0] // 4
    # Pass 1, root to leaves: placements, velocities, bias terms, the bodies' own inertia.
    for j in range(1, nj):
        b = j * _WIDTH
        jt = joints[4 * j]
        par = joints[4 * j + 1]
        iq = joints[4 * j + 2]
        iv = joints[4 * j + 3]
        pl = 12 * j
        fixed = (
            placements[pl], placements[pl + 1], placements[pl + 2], placements[pl + 3],
            placements[pl + 4], placements[pl + 5], placements[pl + 6], placements[pl + 7],
            placements[pl + 8],
        )  # fmt: skip
        jx = 0.0
        jy = 0.0
        jz = 0.0
        if jt >= 4:
            rotation = fixed
            ax = jt - 4
            jx = fixed[ax] * q[iq]
            jy = fixed[3 + ax] * q[iq]
            jz = fixed[6 + ax] * q[iq]
        elif jt == FREE_FLYER:
            motion = quaternion_to_rotation(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6])
            rotation = _product(fixed, motion)
            for c in range(3):
                jx += fixed[c] * q[iq + c]
                jy += fixed[3 + c] * q[iq + c]
                jz += fixed[6 + c] * q[iq + c]
        else:
            rotation = _product(fixed, _axis_rotation(jt - 1, q[iq]))
        for i in range(9):
            s[b + _M + i] = rotation[i]
        s[b + _M + 9] = placements[pl + 9] + jx
        s[b + _M + 10] = placements[pl + 10] + jy
        s[b + _M + 11] = placements[pl + 11] + jz
        # v = M^-1 v_parent + vJ
        if par > 0:
            _act_inv(s, b + _M, s, par * _WIDTH + _V, s, b + _V)
        else:
            for i in range(6):
                s[b + _V + i] = 0.0
        vj0 = 0.0
        vj1 = 0.0
        vj2 = 0.0
        vj3 = 0.0
        vj4 = 0.0
        vj5 = 0.0
        if jt == FREE_FLYER:
            vj0 = v[iv]
            vj1 = v[iv + 1]
            vj2 = v[iv + 2]
            vj3 = v[iv + 3]
            vj4 = v[iv + 4]
            vj5 = v[iv + 5]
        elif jt >= 4:
            ax = jt - 4
            if ax == 0:
                vj0 = v[iv]
            elif ax == 1:
                vj1 = v[iv]
            else:
                vj2 = v[iv]
        else:
            ax = jt - 1
            if ax == 0:
                vj3 = v[iv]
            elif ax == 1:
                vj4 = v[iv]
            else:
                vj5 = v[iv]
        s[b + _V] += vj0
        s[b + _V + 1] += vj1
        s[b + _V + 2] += vj2
        s[b + _V + 3] += vj3
        s[b + _V + 4] += vj4
        s[b + _V + 5] += vj5
        v0 = s[b + _V]
        v1 = s[b + _V + 1]
        v2 = s[b + _V + 2]
        w0 = s[b + _V + 3]
        w1 = s[b + _V + 4]
        w2 = s[b + _V + 5]
        # c = v x vJ (motion cross product): (w x vJ_lin + v x vJ_ang, w x vJ_ang)
        s[b + _C] = (w1 * vj2 - w2 * vj1) + (v1 * vj5 - v2 * vj4)
        s[b + _C + 1] = (w2 * vj0 - w0 * vj2) + (v2 * vj3 - v0 * vj5)
        s[b + _C + 2] = (w0 * vj1 - w1 * vj0) + (v0 * vj4 - v1 * vj3)
        s[b + _C + 3] = w1 * vj5 - w2 * vj4
        s[b + _C + 4] = w2 * vj3 - w0 * vj5
        s[b + _C + 5] = w0 * vj4 - w1 * vj3
        # IA = I; pA = v x* (I v): (w x f, w x n + v x f)
        ib = 3 + 36 * j
        for i in range(36):
            s[b + _IA + i] = dyn[ib + i]
        f0 = 0.0
        f1 = 0.0
        f2 = 0.0
        n0 = 0.0
        n1 = 0.0
        n2 = 0.0
        for k in range(6):
            vk = s[b + _V + k]
            f0 += dyn[ib + k] * vk
            f1 += dyn[ib + 6 + k] * vk
            f2 += dyn[ib + 12 + k] * vk
            n0 += dyn[ib + 18 + k] * vk
            n1 += dyn[ib + 24 + k] * vk
            n2 += dyn[ib + 30 + k] * vk
        s[b + _PA] = w1 * f2 - w2 * f1
        s[b + _PA + 1] = w2 * f0 - w0 * f2
        s[b + _PA + 2] = w0 * f1 - w1 * f0
        s[b + _PA + 3] = (w1 * n2 - w2 * n1) + (v1 * f2 - v2 * f1)
        s[b + _PA + 4] = (w2 * n0 - w0 * n2) + (v2 * f0 - v0 * f2)
        s[b + _PA + 5] = (w0 * n1 - w1 * n0) + (v0 * f1 - v1 * f0)

    # Pass 2, leaves to root: articulated inertias and bias forces.
    w = nj * _WIDTH
    for j in range(nj - 1, 0, -1):
        b = j * _WIDTH
        jt = joints[4 * j]
        par = joints[4 * j + 1]
        iv = joints[4 * j + 3]
        if jt == FREE_FLYER:
            for i in range(6):
                s[b + _UU + i] = tau[iv + i] - s[b + _PA + i]
            continue  # the root: nothing to pass on
        col = jt - 4 if jt >= 4 else jt - 1 + 3
        for i in range(6):
            s[b + _U + i] = s[b + _IA + 6 * i + col]
        dinv = 1.0 / s[b + _U + col]
        s[b + _D] = dinv
        u = tau[iv] - s[b + _PA + col]
        s[b + _UU] = u
        if par == 0:
            continue
        _propagate(s, b, par * _WIDTH, dinv, u * dinv)
    # Pass 3, root to leaves: accelerations.
    for j in range(1, nj):
        b = j * _WIDTH
        jt = joints[4 * j]
        par = joints[4 * j + 1]
        iv = joints[4 * j + 3]
        if par > 0:
            _act_inv(s, b + _M, s, par * _WIDTH + _A, s, b + _A)
        else:
            m = b + _M
            # the root's acceleration is minus gravity, no angular part
            gx = dyn[0]
            gy = dyn[1]
            gz = dyn[2]
            for i in range(3):
                s[b + _A + i] = s[m + i] * gx + s[m + 3 + i] * gy + s[m + 6 + i] * gz
                s[b + _A + 3 + i] = 0.0
        for i in range(6):
            s[b + _A + i] += s[b + _C + i]
        if jt == FREE_FLYER:
            # IA ddq = u - IA a'  ->  ddq = IA^-1 u - a'
            _solve6(s, b + _IA, b + _UU, w)
            for i in range(6):
                qdd = s[w + i] - s[b + _A + i]
                ddq[iv + i] = qdd
                s[b + _A + i] += qdd
            continue
        col = jt - 4 if jt >= 4 else jt - 1 + 3
        ua = 0.0
        for i in range(6):
            ua += s[b + _U + i] * s[b + _A + i]
        qdd = (s[b + _UU] - ua) * s[b + _D]
        ddq[iv] = qdd
        s[b + _A + col] += qdd


@numba.njit(cache=True, inline="always")
def _ia_row(s: np.ndarray, b: int, i: int, dinv: float):
    """Row i of the inertia the joint at block b passes on, Ia = IA - U U^T / D (a 6-tuple)."""
    ui = s[b + _U + i] * dinv
    r = b + _IA + 6 * i
    u = b + _U
    return (
        s[r] - ui * s[u], s[r + 1] - ui * s[u + 1], s[r + 2] - ui * s[u + 2],
        s[r + 3] - ui * s[u + 3], s[r + 4] - ui * s[u + 4], s[r + 5] - ui * s[u + 5],
    )  # fmt: skip


@numba.njit(cache=True, inline="always")
def _times_x(a, rt, k):
    """The row ``a`` (6-tuple) times X = [[Rt, K], [0, Rt]] (Rt, K row-major 9-tuples)."""
    return (
        a[0] * rt[0] + a[1] * rt[3] + a[2] * rt[6],
        a[0] * rt[1] + a[1] * rt[4] + a[2] * rt[7],
        a[0] * rt[2] + a[1] * rt[5] + a[2] * rt[8],
        a[0] * k[0] + a[1] * k[3] + a[2] * k[6] + a[3] * rt[0] + a[4] * rt[3] + a[5] * rt[6],
        a[0] * k[1] + a[1] * k[4] + a[2] * k[7] + a[3] * rt[1] + a[4] * rt[4] + a[5] * rt[7],
        a[0] * k[2] + a[1] * k[5] + a[2] * k[8] + a[3] * rt[2] + a[4] * rt[5] + a[5] * rt[8],
    )


@numba.njit(cache=True, inline="always")
def _dot6(a, c0, c1, c2, c3, c4, c5) -> float:
    return a[0] * c0 + a[1] * c1 + a[2] * c2 + a[3] * c3 + a[4] * c4 + a[5] * c5


@numba.njit(cache=True)
def _propagate(s: np.ndarray, b: int, pb: int, dinv: float, uu: float) -> None:
    """Add what the one-dof joint at block b passes to its parent's block pb: IA_par += X^T Ia X
    and pA_par += X^T pa, with Ia = IA - U U^T / D, pa = pA + Ia c + U u / D and X the motion
    transform parent -> child [[Rt, K], [0, Rt]], K = -Rt [p]x, of the joint's placement.

    Everything in local variables (a store into the scratch array would make the compiler
    reload what it might alias).
    """
    m = b + _M
    rt = (s[m], s[m + 3], s[m + 6], s[m + 1], s[m + 4], s[m + 7], s[m + 2], s[m + 5], s[m + 8])
    px = s[m + 9]
    py = s[m + 10]
    pz = s[m + 11]
    k = (
        -(rt[1] * pz - rt[2] * py), -(rt[2] * px - rt[0] * pz), -(rt[0] * py - rt[1] * px),
        -(rt[4] * pz - rt[5] * py), -(rt[5] * px - rt[3] * pz), -(rt[3] * py - rt[4] * px),
        -(rt[7] * pz - rt[8] * py), -(rt[8] * px - rt[6] * pz), -(rt[6] * py - rt[7] * px),
    )  # fmt: skip
    c = b + _C
    c0, c1, c2, c3, c4, c5 = s[c], s[c + 1], s[c + 2], s[c + 3], s[c + 4], s[c + 5]
    a0 = _ia_row(s, b, 0, dinv)
    a1 = _ia_row(s, b, 1, dinv)
    a2 = _ia_row(s, b, 2, dinv)
    a3 = _ia_row(s, b, 3, dinv)
    a4 = _ia_row(s, b, 4, dinv)
    a5 = _ia_row(s, b, 5, dinv)
    u = b + _U
    p = b + _PA
    f0 = s[p] + s[u] * uu + _dot6(a0, c0, c1, c2, c3, c4, c5)
    f1 = s[p + 1] + s[u + 1] * uu + _dot6(a1, c0, c1, c2, c3, c4, c5)
    f2 = s[p + 2] + s[u + 2] * uu + _dot6(a2, c0, c1, c2, c3, c4, c5)
    n0 = s[p + 3] + s[u + 3] * uu + _dot6(a3, c0, c1, c2, c3, c4, c5)
    n1 = s[p + 4] + s[u + 4] * uu + _dot6(a4, c0, c1, c2, c3, c4, c5)
    n2 = s[p + 5] + s[u + 5] * uu + _dot6(a5, c0, c1, c2, c3, c4, c5)
    y0 = _times_x(a0, rt, k)
    y1 = _times_x(a1, rt, k)
    y2 = _times_x(a2, rt, k)
    y3 = _times_x(a3, rt, k)
    y4 = _times_x(a4, rt, k)
    y5 = _times_x(a5, rt, k)
    # X^T Y: row r < 3 of X^T is (Rt[:, r]; 0)^T, row 3 + r is (K[:, r]; Rt[:, r])^T.
    ia = pb + _IA
    for r in range(3):
        t0 = rt[r]
        t1 = rt[3 + r]
        t2 = rt[6 + r]
        k0 = k[r]
        k1 = k[3 + r]
        k2 = k[6 + r]
        for col in range(6):
            s[ia + 6 * r + col] += t0 * y0[col] + t1 * y1[col] + t2 * y2[col]
            s[ia + 6 * (3 + r) + col] += (
                k0 * y0[col] + k1 * y1[col] + k2 * y2[col]
                + t0 * y3[col] + t1 * y4[col] + t2 * y5[col]
            )  # fmt: skip
        s[pb + _PA + r] += t0 * f0 + t1 * f1 + t2 * f2
        s[pb + _PA + 3 + r] += k0 * f0 + k1 * f1 + k2 * f2 + t0 * n0 + t1 * n1 + t2 * n2


@numba.njit(cache=True)
def _solve6(s: np.ndarray, ia: int, rhs: int, w: int) -> None:
    """s[w:w+6] = IA^-1 s[rhs:rhs+6] for the symmetric positive definite 6x6 IA at s[ia]
    (Cholesky), using s[w+6:w+42] for the factor."""
    L = w + 6
    for i in range(6):
        for k in range(i + 1):
            acc = s[ia + 6 * i + k]
            for m in range(k):
                acc -= s[L + 6 * i + m] * s[L + 6 * k + m]
            if i == k:
                s[L + 6 * i + i] = math.sqrt(acc)
            else:
                s[L + 6 * i + k] = acc / s[L + 6 * k + k]
    for i in range(6):
        acc = s[rhs + i]
        for m in range(i):
            acc -= s[L + 6 * i + m] * s[w + m]
        s[w + i] = acc / s[L + 6 * i + i]
    for i in range(5, -1, -1):
        acc = s[w + i]
        for m in range(i + 1, 6):
            acc -= s[L + 6 * m + i] * s[w + m]
        s[w + i] = acc / s[L + 6 * i + i]


# -- the planar tree: everything in the x-z plane -------------------------------------------------
#
# A tree whose joints are all revolute about y or prismatic along x or z, whose joint placements
# rotate about y only and whose gravity lies in x-z (Spring Flamingo) moves in the x-z plane:
# the planar blocks of every spatial quantity, motion (vx, vz, wy) and force (fx, fz, ny), close
# on themselves (a transform about y maps planar motion to planar motion; the lateral offsets of
# the legs enter only the blocks no joint can move), so the ABA runs on 3-vectors and 3x3
# inertias: the same accelerations as the spatial one to round-off, at a fraction of the work.

PLANAR_REVOLUTE_Y, PLANAR_PRISMATIC_X, PLANAR_PRISMATIC_Z = 2, 4, 6
#: The rows and columns of the 6x6 spatial quantities kept in the plane: vx, vz, wy.
_PLANAR_AXES = (0, 2, 4)

_PM = 0  # cos, sin of the placement angle about y, then its x and z (4)
_PV = 4  # planar velocity (3)
_PC = 7  # bias acceleration (3)
_PIA = 10  # articulated inertia 3x3 (9)
_PPA = 19  # articulated bias force (3)
_PAC = 22  # acceleration (3)
_PU = 25  # IA S (3)
_PD = 28  # 1 / D
_PUU = 29  # tau - S^T pA
_PWIDTH = 30


def planar_scratch_size(n_joints: int) -> int:
    """Floats of the ``scratch`` array :func:`planar_aba` needs."""
    return n_joints * _PWIDTH


def planar_constants(model: pin.Model) -> np.ndarray:
    """``dyn`` of a planar tree for :func:`planar_aba`: minus gravity in x and z (2), then per
    joint the angle about y of its placement, its x and z (3) and its planar inertia (3x3
    row-major: the (vx, vz, wy) block of the 6x6 spatial inertia).

    Raises
    ------
    ValueError
        If a joint is not revolute about y or prismatic along x or z, a placement turns about
        another axis, or gravity has a y component: the tree is not planar in x-z.
    """
    kinds = {"JointModelRY", "JointModelPX", "JointModelPZ"}
    gravity = np.asarray(model.gravity.linear, dtype=float)
    if gravity[1] != 0.0 or np.any(model.gravity.angular != 0.0):
        raise ValueError(f"gravity {gravity} is not in the x-z plane")
    rows = [-gravity[[0, 2]]]
    keep = list(_PLANAR_AXES)
    for j in range(model.njoints):
        if j > 0 and model.joints[j].shortname() not in kinds:
            raise ValueError(
                f"joint {model.names[j]!r} of type {model.joints[j].shortname()} is not planar"
            )
        rotation = model.jointPlacements[j].rotation
        angle = float(np.arctan2(rotation[0, 2], rotation[0, 0]))
        if not np.allclose(rotation, pin.utils.rotate("y", angle), atol=1e-12):
            raise ValueError(f"the placement of joint {model.names[j]!r} does not turn about y")
        t = model.jointPlacements[j].translation
        inertia = np.asarray(model.inertias[j].matrix())[np.ix_(keep, keep)]
        rows.append(np.concatenate([[angle, t[0], t[2]], inertia.ravel()]))
    return np.concatenate(rows)


@numba.njit(cache=True)
def planar_aba(
    q: np.ndarray,
    v: np.ndarray,
    tau: np.ndarray,
    joints: np.ndarray,
    dyn: np.ndarray,
    s: np.ndarray,
    ddq: np.ndarray,
) -> None:
    """ddq = ABA(q, v, tau) of a planar tree (``joints`` flat, ``dyn`` of
    :func:`planar_constants`, ``s`` of :func:`planar_scratch_size`).

    Planar motion (vx, vz, w), force (fx, fz, n). Parent -> child motion transform of a
    placement (angle a, x, z): X = [[c, -s, c z + s x], [s, c, s z - c x], [0, 0, 1]].
    """
    nj = joints.shape[0] // 4
    for j in range(1, nj):
        b = j * _PWIDTH
        jt = joints[4 * j]
        par = joints[4 * j + 1]
        iq = joints[4 * j + 2]
        iv = joints[4 * j + 3]
        d = 2 + 12 * j
        angle = dyn[d]
        px = dyn[d + 1]
        pz = dyn[d + 2]
        ct = math.cos(angle)
        st = math.sin(angle)
        vjx = 0.0
        vjz = 0.0
        wj = 0.0
        if jt == PLANAR_REVOLUTE_Y:
            angle += q[iq]
            wj = v[iv]
        elif jt == PLANAR_PRISMATIC_X:
            # R_y(a) e_x = (cos a, -sin a) in (x, z)
            px += ct * q[iq]
            pz -= st * q[iq]
            vjx = v[iv]
        else:
            # R_y(a) e_z = (sin a, cos a)
            px += st * q[iq]
            pz += ct * q[iq]
            vjz = v[iv]
        c = math.cos(angle) if jt == PLANAR_REVOLUTE_Y else ct
        sn = math.sin(angle) if jt == PLANAR_REVOLUTE_Y else st
        s[b + _PM] = c
        s[b + _PM + 1] = sn
        s[b + _PM + 2] = px
        s[b + _PM + 3] = pz
        if par > 0:
            pb = par * _PWIDTH + _PV
            pvx = s[pb]
            pvz = s[pb + 1]
            pw = s[pb + 2]
            ux = pvx + pz * pw
            uz = pvz - px * pw
            vx = c * ux - sn * uz + vjx
            vz = sn * ux + c * uz + vjz
            w = pw + wj
        else:
            vx = vjx
            vz = vjz
            w = wj
        s[b + _PV] = vx
        s[b + _PV + 1] = vz
        s[b + _PV + 2] = w
        # c = v x vJ: (w vJz - vz wJ, -w vJx + vx wJ, 0)
        s[b + _PC] = w * vjz - vz * wj
        s[b + _PC + 1] = vx * wj - w * vjx
        s[b + _PC + 2] = 0.0
        ib = d + 3
        for i in range(9):
            s[b + _PIA + i] = dyn[ib + i]
        fx = dyn[ib] * vx + dyn[ib + 1] * vz + dyn[ib + 2] * w
        fz = dyn[ib + 3] * vx + dyn[ib + 4] * vz + dyn[ib + 5] * w
        # v x* f: (w fz, -w fx, vz fx - vx fz)
        s[b + _PPA] = w * fz
        s[b + _PPA + 1] = -w * fx
        s[b + _PPA + 2] = vz * fx - vx * fz
    for j in range(nj - 1, 0, -1):
        b = j * _PWIDTH
        jt = joints[4 * j]
        par = joints[4 * j + 1]
        iv = joints[4 * j + 3]
        col = 2 if jt == PLANAR_REVOLUTE_Y else (0 if jt == PLANAR_PRISMATIC_X else 1)
        u0 = s[b + _PIA + col]
        u1 = s[b + _PIA + 3 + col]
        u2 = s[b + _PIA + 6 + col]
        s[b + _PU] = u0
        s[b + _PU + 1] = u1
        s[b + _PU + 2] = u2
        dinv = 1.0 / s[b + _PU + col]
        s[b + _PD] = dinv
        u = tau[iv] - s[b + _PPA + col]
        s[b + _PUU] = u
        if par == 0:
            continue
        a = b + _PIA
        i00 = s[a] - u0 * dinv * u0
        i01 = s[a + 1] - u0 * dinv * u1
        i02 = s[a + 2] - u0 * dinv * u2
        i10 = s[a + 3] - u1 * dinv * u0
        i11 = s[a + 4] - u1 * dinv * u1
        i12 = s[a + 5] - u1 * dinv * u2
        i20 = s[a + 6] - u2 * dinv * u0
        i21 = s[a + 7] - u2 * dinv * u1
        i22 = s[a + 8] - u2 * dinv * u2
        c0 = s[b + _PC]
        c1 = s[b + _PC + 1]
        uu = u * dinv
        f0 = s[b + _PPA] + i00 * c0 + i01 * c1 + u0 * uu
        f1 = s[b + _PPA + 1] + i10 * c0 + i11 * c1 + u1 * uu
        f2 = s[b + _PPA + 2] + i20 * c0 + i21 * c1 + u2 * uu
        c = s[b + _PM]
        sn = s[b + _PM + 1]
        px = s[b + _PM + 2]
        pz = s[b + _PM + 3]
        # X = [[c, -sn, e], [sn, c, g], [0, 0, 1]]
        e = c * pz + sn * px
        g = sn * pz - c * px
        # Y = Ia X
        y00 = i00 * c + i01 * sn
        y01 = -i00 * sn + i01 * c
        y02 = i00 * e + i01 * g + i02
        y10 = i10 * c + i11 * sn
        y11 = -i10 * sn + i11 * c
        y12 = i10 * e + i11 * g + i12
        y20 = i20 * c + i21 * sn
        y21 = -i20 * sn + i21 * c
        y22 = i20 * e + i21 * g + i22
        # IA_par += X^T Y, X^T = [[c, sn, 0], [-sn, c, 0], [e, g, 1]]
        pa = par * _PWIDTH + _PIA
        s[pa] += c * y00 + sn * y10
        s[pa + 1] += c * y01 + sn * y11
        s[pa + 2] += c * y02 + sn * y12
        s[pa + 3] += -sn * y00 + c * y10
        s[pa + 4] += -sn * y01 + c * y11
        s[pa + 5] += -sn * y02 + c * y12
        s[pa + 6] += e * y00 + g * y10 + y20
        s[pa + 7] += e * y01 + g * y11 + y21
        s[pa + 8] += e * y02 + g * y12 + y22
        pp = par * _PWIDTH + _PPA
        s[pp] += c * f0 + sn * f1
        s[pp + 1] += -sn * f0 + c * f1
        s[pp + 2] += e * f0 + g * f1 + f2
    for j in range(1, nj):
        b = j * _PWIDTH
        jt = joints[4 * j]
        par = joints[4 * j + 1]
        iv = joints[4 * j + 3]
        c = s[b + _PM]
        sn = s[b + _PM + 1]
        px = s[b + _PM + 2]
        pz = s[b + _PM + 3]
        if par > 0:
            pb = par * _PWIDTH + _PAC
            ax = s[pb]
            az = s[pb + 1]
            aw = s[pb + 2]
        else:
            ax = dyn[0]
            az = dyn[1]
            aw = 0.0
        ux = ax + pz * aw
        uz = az - px * aw
        a0 = c * ux - sn * uz + s[b + _PC]
        a1 = sn * ux + c * uz + s[b + _PC + 1]
        a2 = aw
        qdd = (s[b + _PUU] - s[b + _PU] * a0 - s[b + _PU + 1] * a1 - s[b + _PU + 2] * a2) * s[
            b + _PD
        ]
        ddq[iv] = qdd
        if jt == PLANAR_REVOLUTE_Y:
            a2 += qdd
        elif jt == PLANAR_PRISMATIC_X:
            a0 += qdd
        else:
            a1 += qdd
        s[b + _PAC] = a0
        s[b + _PAC + 1] = a1
        s[b + _PAC + 2] = a2


# -- either, by the tree ----------------------------------------------------------------------

SPATIAL, PLANAR = 0, 1


def tree_constants(model: pin.Model) -> np.ndarray:
    """``dyn`` for :func:`tree_aba`: :data:`PLANAR` then :func:`planar_constants` for a tree
    planar in x-z, else :data:`SPATIAL` then :func:`dynamics_constants`."""
    try:
        return np.concatenate([[PLANAR], planar_constants(model)])
    except ValueError:
        return np.concatenate([[SPATIAL], dynamics_constants(model)])


def tree_scratch_size(n_joints: int) -> int:
    """Floats of the ``scratch`` array :func:`tree_aba` needs (either algorithm)."""
    return max(scratch_size(n_joints), planar_scratch_size(n_joints))


@numba.njit(cache=True, inline="always")
def tree_aba(
    q: np.ndarray,
    v: np.ndarray,
    tau: np.ndarray,
    joints: np.ndarray,
    placements: np.ndarray,
    dyn: np.ndarray,
    s: np.ndarray,
    ddq: np.ndarray,
) -> None:
    """:func:`planar_aba` or :func:`aba`, as ``dyn`` (:func:`tree_constants`) says."""
    if dyn[0] == PLANAR:
        planar_aba(q, v, tau, joints, dyn[1:], s, ddq)
    else:
        aba(q, v, tau, joints, placements, dyn[1:], s, ddq)
