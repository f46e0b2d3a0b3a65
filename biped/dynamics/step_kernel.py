"""The fused physics kernel: everything of one physics step but ``pin.aba``, in one Numba call.

A step of semi-implicit Euler is: generalized forces at (q, v) [actuators, soft stops, ground
contact through J^T f], then ``a = aba(q, v, tau)`` in Pinocchio, then ``v += a dt`` and
``q = q (+) v dt``. Each argument of a Numba call, and each sub-array a kernel slices out, costs
tens of nanoseconds, about what the physics of a whole step costs; so the simulator's arrays
travel packed in five arrays, grouped into a few 2-D blocks whose layout :class:`KernelLayout`
owns and the kernel unpacks once.

Modes are bit flags: ``INTEGRATE`` (advance q, v with the ``ddq`` from aba), ``PASSIVE`` (soft
stops and contact forces at the current state), ``ACTUATE`` (actuator torques from the held
command, through the torque limit and the first-order lag) and ``EXTERNAL`` (the world forces in
the external-force slots, J^T f at the current poses, added to the passive forces), summed into
``tau_total``. ``EXTERNAL`` alone adds the slots' forces to the passive forces already computed at
the current state (for a push that starts now).

The simulator calls the kernels through :func:`physics_kernel_at` and :func:`actuate_kernel_at`,
which take the five arrays as one :func:`address_table`: Numba's dispatcher unboxes each array
argument (about 0.1 us), and slicing the unboxed arrays into the blocks cost 0.3 us more than
slicing views built from raw addresses, so the table saves about 0.75 us of each call, a tenth
of a step. :func:`physics_kernel` and :func:`actuate_kernel` are inlined into them (a call between
compiled functions that pass six arrays costs 0.15 us; the price is about 5 s more of the
one-time compile), and the simulator calls their compiled functions directly
(:func:`direct_kernels`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from biped.bare_views import float_pointer, int_pointer
from biped.dynamics.contact import contact_force
from biped.dynamics.kinematics import add_point_force, forward_kinematics, integrate, point_velocity
from biped.dynamics.terrain import terrain_depth_normal

INTEGRATE = 1
PASSIVE = 2
ACTUATE = 4
EXTERNAL = 8

#: External forces that may act at one time (slots of the external-force blocks).
MAX_EXTERNAL_FORCES = 4
#: Columns of a row of the external-force block: the world force (N), then the point of
#: application in its joint's frame (m).
EXTERNAL_FORCE, EXTERNAL_POINT = 0, 3
EXTERNAL_COLUMNS = 6

OK = 0
NONFINITE_ACCELERATION = 1
NONFINITE_STATE = 2
DEEP_PENETRATION = 3
NONFINITE_COMMAND = 4
RUNAWAY_SPEED = 5
#: A speed no part of these robots reaches while walking, falling, or even thrown at the
#: ground (m/s or rad/s): beyond it the integration itself has blown up (blow-ups pass it by
#: orders of magnitude within a step or two), and the state is refused before it turns into
#: inf, or drives a point into the ground to be blamed on the contact.
BLOW_UP_SPEED = 1000.0
STATUS_MESSAGES = {
    NONFINITE_ACCELERATION: "the acceleration from aba is not finite",
    NONFINITE_STATE: "the state is not finite",
    DEEP_PENETRATION: "a contact point penetrated deeper than max_penetration_m",
    NONFINITE_COMMAND: "the torque command is not finite",
    RUNAWAY_SPEED: f"the state blew up: a speed passed {BLOW_UP_SPEED:g} m/s or rad/s",
}

#: Columns of a row of the per-point state block (the velocity is kept for points in contact
#: only: a point in the air needs none).
ANCHOR, FORCE, POSITION, VELOCITY, DEPTH = 0, 3, 6, 9, 12
POINT_COLUMNS = 13
#: Rows of the generalized-force block (2, nv), and of the actuator block (2, na).
TAU_TOTAL, TAU_PASSIVE = 0, 1
CMD, APPLIED = 0, 1

_HEADER = 7  # nq, nv, nj, npt, na, ns, nk


@dataclass(frozen=True)
class KernelLayout:
    """Sizes of the packed arrays, and where each block of the state lies."""

    nq: int
    nv: int
    n_joints: int
    n_points: int
    n_actuators: int
    n_stops: int
    n_knots: int

    def state_slices(self) -> dict[str, slice]:
        """Blocks of the float state: q, v, generalized forces (2, nv), actuators (2, na),
        points (npt, 13), foot forces (2, 3), joint poses (nj, 12), external
        forces (MAX_EXTERNAL_FORCES, 6)."""
        return _slices(
            [
                ("q", self.nq),
                ("v", self.nv),
                ("tau", 2 * self.nv),
                ("actuators", 2 * self.n_actuators),
                ("points", POINT_COLUMNS * self.n_points),
                ("foot_force", 6),
                ("poses", 12 * self.n_joints),
                ("external", EXTERNAL_COLUMNS * MAX_EXTERNAL_FORCES),
            ]
        )

    def flag_slices(self) -> dict[str, slice]:
        """Blocks of the int state: point contact flags; per foot contact, touchdowns, liftoffs;
        the number of body (not foot) points on the ground; the joint of each external-force
        slot (0: the slot is empty)."""
        return _slices(
            [
                ("contact", self.n_points),
                ("foot_contact", 2),
                ("touchdowns", 2),
                ("liftoffs", 2),
                ("body_contact", 1),
                ("external_joint", MAX_EXTERNAL_FORCES),
            ]
        )

    def pack_ints(self, joints, points, act_v, stops) -> np.ndarray:
        """Header, joints (nj, 4), points (npt, 2: joint, foot 0 left 1 right 2 body), act_v (na,),
        stops (ns, 2),
        all flattened row by row."""
        header = [
            self.nq,
            self.nv,
            self.n_joints,
            self.n_points,
            self.n_actuators,
            self.n_stops,
            self.n_knots,
        ]
        parts = [header, joints, points, act_v, stops]
        return np.concatenate([np.asarray(p, dtype=np.int64).ravel() for p in parts])

    def pack_floats(self, dt, lag_alpha, contact, placements, local, limits, stops, knots):
        """dt, lag, contact (6), placements (nj, 12), local (npt, 3), limits (na,), stops (ns, 4),
        terrain knots (2, nk: x then z), all flattened row by row."""
        parts = [[dt, lag_alpha], contact, placements, local, limits, stops, knots]
        return np.concatenate([np.asarray(p, dtype=np.float64).ravel() for p in parts])


def _slices(sizes: list[tuple[str, int]]) -> dict[str, slice]:
    out = {}
    start = 0
    for name, n in sizes:
        out[name] = slice(start, start + n)
        start += n
    out["_size"] = slice(0, start)
    return out


@numba.njit(cache=True, inline="always")
def physics_kernel(
    mode: int, x: np.ndarray, flags: np.ndarray, fp: np.ndarray, ip: np.ndarray, ddq: np.ndarray
) -> int:
    """Run the parts of a physics step named by ``mode``; return a status code (0 is OK)."""
    nq, nv, nj, npt, na, ns, nk = ip[0], ip[1], ip[2], ip[3], ip[4], ip[5], ip[6]
    # Flat 1-D blocks only: a slice costs tens of nanoseconds, a reshape about a hundred.
    o = _HEADER
    joints = ip[o : o + 4 * nj]  # rows of (type, parent, idx_q, idx_v)
    o += 4 * nj
    point_ids = ip[o : o + 2 * npt]  # rows of (joint, foot)
    o += 2 * npt
    act_v = ip[o : o + na]
    o += na
    stop_ids = ip[o : o + 2 * ns]  # rows of (idx_q, idx_v)

    dt = fp[0]
    lag_alpha = fp[1]
    contact = fp[2:8]
    o = 8
    placements = fp[o : o + 12 * nj]
    o += 12 * nj
    local = fp[o : o + 3 * npt]
    o += 3 * npt
    limits = fp[o : o + na]
    o += na
    stops = fp[o : o + 4 * ns]  # rows of (lower, upper, stiffness, damping)
    o += 4 * ns
    x_knots = fp[o : o + nk]
    z_knots = fp[o + nk : o + 2 * nk]

    q = x[0:nq]
    o = nq
    v = x[o : o + nv]
    o += nv
    tau_total = x[o : o + nv]
    passive = x[o + nv : o + 2 * nv]
    o += 2 * nv
    cmd = x[o : o + na]
    applied = x[o + na : o + 2 * na]
    o += 2 * na
    pts = x[o : o + POINT_COLUMNS * npt]  # rows of POINT_COLUMNS
    o += POINT_COLUMNS * npt
    foot_force = x[o : o + 6]  # rows of 3
    o += 6
    poses = x[o : o + 12 * nj]
    o += 12 * nj
    external = x[o : o + EXTERNAL_COLUMNS * MAX_EXTERNAL_FORCES]
    # flags: [contact (npt), foot_contact (2), touchdowns (2), liftoffs (2), body_contact (1),
    # external_joint (MAX_EXTERNAL_FORCES)]
    fc = npt

    if mode & INTEGRATE:
        for i in range(nv):
            if not math.isfinite(ddq[i]):
                return NONFINITE_ACCELERATION
            v[i] += dt * ddq[i]
        integrate(q, v, dt, joints)
        for i in range(nq):
            if not math.isfinite(q[i]):
                return NONFINITE_STATE
        for i in range(nv):
            if not math.isfinite(v[i]):
                return NONFINITE_STATE
            if abs(v[i]) > BLOW_UP_SPEED:
                return RUNAWAY_SPEED

    status = OK
    if mode & PASSIVE:
        passive[:] = 0.0
        for s in range(ns):
            iq = stop_ids[2 * s]
            iv = stop_ids[2 * s + 1]
            lo = stops[4 * s]
            hi = stops[4 * s + 1]
            if q[iq] < lo:
                t = stops[4 * s + 2] * (lo - q[iq]) - stops[4 * s + 3] * v[iv]
                passive[iv] += max(t, 0.0)
            elif q[iq] > hi:
                t = stops[4 * s + 2] * (hi - q[iq]) - stops[4 * s + 3] * v[iv]
                passive[iv] += min(t, 0.0)
        forward_kinematics(q, joints, placements, poses)
        foot_force[:] = 0.0
        on_left = 0
        on_right = 0
        on_body = 0
        for c in range(npt):
            j = point_ids[2 * c]
            P = 12 * j
            lx = local[3 * c]
            ly = local[3 * c + 1]
            lz = local[3 * c + 2]
            px = poses[P + 9] + poses[P] * lx + poses[P + 1] * ly + poses[P + 2] * lz
            py = poses[P + 10] + poses[P + 3] * lx + poses[P + 4] * ly + poses[P + 5] * lz
            pz = poses[P + 11] + poses[P + 6] * lx + poses[P + 7] * ly + poses[P + 8] * lz
            r = POINT_COLUMNS * c
            # The anchor and flag of the previous step: a point in contact keeps the surface
            # it touched down on (feature tracking near a riser, terrain_depth_normal).
            depth, nx, nz = terrain_depth_normal(
                x_knots, z_knots, px, pz, pts[r + ANCHOR], pts[r + ANCHOR + 2], flags[c]
            )
            pts[r + POSITION] = px
            pts[r + POSITION + 1] = py
            pts[r + POSITION + 2] = pz
            if depth <= 0.0:
                # In the air (most body points, the swing foot): no force, so no need of the
                # point's velocity, the costly part (a walk up the tree).
                flags[c] = 0
                pts[r + FORCE] = 0.0
                pts[r + FORCE + 1] = 0.0
                pts[r + FORCE + 2] = 0.0
                pts[r + DEPTH] = depth
                continue
            vx, vy, vz = point_velocity(j, px, py, pz, v, joints, poses)
            flag, depth, fx, fy, fz, ax, ay, az = contact_force(
                px, py, pz, vx, vy, vz, depth, nx, nz, contact,
                pts[r + ANCHOR], pts[r + ANCHOR + 1], pts[r + ANCHOR + 2], flags[c],
            )  # fmt: skip
            flags[c] = flag
            pts[r + ANCHOR] = ax
            pts[r + ANCHOR + 1] = ay
            pts[r + ANCHOR + 2] = az
            pts[r + FORCE] = fx
            pts[r + FORCE + 1] = fy
            pts[r + FORCE + 2] = fz
            pts[r + VELOCITY] = vx
            pts[r + VELOCITY + 1] = vy
            pts[r + VELOCITY + 2] = vz
            pts[r + DEPTH] = depth
            if depth > contact[5]:
                status = DEEP_PENETRATION
            if flag:
                add_point_force(j, px, py, pz, fx, fy, fz, joints, poses, passive)
                foot = point_ids[2 * c + 1]
                if foot == 2:
                    on_body += 1
                    continue
                foot_force[3 * foot] += fx
                foot_force[3 * foot + 1] += fy
                foot_force[3 * foot + 2] += fz
                if foot == 0:
                    on_left = 1
                else:
                    on_right = 1
        for foot in range(2):
            now = on_left if foot == 0 else on_right
            if now and not flags[fc + foot]:
                flags[fc + 2 + foot] += 1
            elif flags[fc + foot] and not now:
                flags[fc + 4 + foot] += 1
            flags[fc + foot] = now
        flags[fc + 6] = on_body

    if mode & EXTERNAL:
        slot_joints = flags[fc + 7 : fc + 7 + MAX_EXTERNAL_FORCES]
        add_external_forces(external, slot_joints, joints, poses, passive)

    if mode & ACTUATE and not apply_actuators(cmd, applied, limits, lag_alpha):
        return NONFINITE_COMMAND
    if mode & (PASSIVE | ACTUATE | EXTERNAL):
        sum_torques(tau_total, passive, applied, act_v)
    return status


@numba.njit(cache=True)
def add_external_forces(
    external: np.ndarray,
    slot_joints: np.ndarray,
    joints: np.ndarray,
    poses: np.ndarray,
    tau: np.ndarray,
) -> None:
    """Add J(p)^T f of each filled slot to ``tau``, p its point at the current ``poses``."""
    for s in range(slot_joints.shape[0]):
        j = slot_joints[s]
        if j <= 0:
            continue
        r = EXTERNAL_COLUMNS * s
        P = 12 * j
        lx = external[r + EXTERNAL_POINT]
        ly = external[r + EXTERNAL_POINT + 1]
        lz = external[r + EXTERNAL_POINT + 2]
        px = poses[P + 9] + poses[P] * lx + poses[P + 1] * ly + poses[P + 2] * lz
        py = poses[P + 10] + poses[P + 3] * lx + poses[P + 4] * ly + poses[P + 5] * lz
        pz = poses[P + 11] + poses[P + 6] * lx + poses[P + 7] * ly + poses[P + 8] * lz
        fx = external[r + EXTERNAL_FORCE]
        fy = external[r + EXTERNAL_FORCE + 1]
        fz = external[r + EXTERNAL_FORCE + 2]
        add_point_force(j, px, py, pz, fx, fy, fz, joints, poses, tau)


@numba.njit(cache=True, inline="always")
def apply_actuators(
    cmd: np.ndarray, applied: np.ndarray, limits: np.ndarray, lag_alpha: float
) -> bool:
    """One physics step of the actuators: limit the command, then the first-order lag.

    ``lag_alpha = 1 - exp(-dt / T)`` (1 without lag). False if a command is not finite.
    """
    for a in range(cmd.shape[0]):
        command = cmd[a]
        if not math.isfinite(command):
            return False
        lim = limits[a]
        if command > lim:
            command = lim
        elif command < -lim:
            command = -lim
        applied[a] += lag_alpha * (command - applied[a])
    return True


@numba.njit(cache=True, inline="always")
def sum_torques(
    tau_total: np.ndarray, passive: np.ndarray, applied: np.ndarray, act_v: np.ndarray
) -> None:
    """tau_total = passive + S^T applied: the generalized force that goes to ``pin.aba``."""
    for i in range(tau_total.shape[0]):
        tau_total[i] = passive[i]
    for a in range(act_v.shape[0]):
        tau_total[act_v[a]] += applied[a]


@numba.njit(cache=True, inline="always")
def actuate_kernel(
    command: np.ndarray, x: np.ndarray, flags: np.ndarray, fp: np.ndarray, ip: np.ndarray
) -> int:
    """A new control period: take the ``command``, clear the period's events, ``ACTUATE``.

    It runs once per control period, when the passive forces of the current state are already
    known, and touches only what it needs: six slices instead of the full unpack.
    """
    nq, nv, nj, npt, na = ip[0], ip[1], ip[2], ip[3], ip[4]
    for i in range(4):  # touchdowns and lift-offs of both feet
        flags[npt + 2 + i] = 0
    o = _HEADER + 4 * nj + 2 * npt
    act_v = ip[o : o + na]
    o = 8 + 12 * nj + 3 * npt
    limits = fp[o : o + na]
    o = nq + nv
    tau_total = x[o : o + nv]
    passive = x[o + nv : o + 2 * nv]
    o += 2 * nv
    cmd = x[o : o + na]
    applied = x[o + na : o + 2 * na]
    cmd[:] = command
    if not apply_actuators(cmd, applied, limits, fp[1]):
        return NONFINITE_COMMAND
    sum_torques(tau_total, passive, applied, act_v)
    return OK


#: Rows of an :func:`address_table`: each (address, length) of one of the kernel's arrays.
_TABLE_X, _TABLE_FLAGS, _TABLE_FP, _TABLE_IP, _TABLE_DDQ = 0, 2, 4, 6, 8


def address_table(
    x: np.ndarray, flags: np.ndarray, fp: np.ndarray, ip: np.ndarray, ddq: np.ndarray
) -> np.ndarray:
    """The (address, length) of each of the kernels' five arrays, for the ``_at`` kernels.

    The kernels read and write the arrays' memory through it: the caller keeps the five arrays
    alive, and never resizes them, for as long as it uses the table (the :class:`Simulator`
    holds both, and makes a new table when it replaces an array).

    Raises
    ------
    ValueError
        If an array is not one-dimensional and contiguous, of float64 (``x``, ``fp``, ``ddq``)
        or int64 (``flags``, ``ip``).
    """
    arrays = {"x": (x, np.float64), "flags": (flags, np.int64), "fp": (fp, np.float64),
              "ip": (ip, np.int64), "ddq": (ddq, np.float64)}  # fmt: skip
    rows = []
    for name, (a, dtype) in arrays.items():
        if not (
            isinstance(a, np.ndarray) and a.dtype == dtype and a.ndim == 1 and a.flags.c_contiguous
        ):
            raise ValueError(
                f"{name} must be a contiguous 1-D {np.dtype(dtype).name} array, got "
                f"{getattr(a, 'dtype', type(a).__name__)} of shape {np.shape(a)}"
            )
        rows.append((a.ctypes.data, a.size))
    return np.array(rows, dtype=np.int64).ravel()


@numba.njit(cache=True, inline="always")
def _arrays(table: np.ndarray):
    """The five arrays of an :func:`address_table`, as views without a reference count."""
    x = numba.carray(float_pointer(table[_TABLE_X]), table[_TABLE_X + 1])
    flags = numba.carray(int_pointer(table[_TABLE_FLAGS]), table[_TABLE_FLAGS + 1])
    fp = numba.carray(float_pointer(table[_TABLE_FP]), table[_TABLE_FP + 1])
    ip = numba.carray(int_pointer(table[_TABLE_IP]), table[_TABLE_IP + 1])
    ddq = numba.carray(float_pointer(table[_TABLE_DDQ]), table[_TABLE_DDQ + 1])
    return x, flags, fp, ip, ddq


@numba.njit(cache=True)
def physics_kernel_at(mode: int, table: np.ndarray) -> int:
    """:func:`physics_kernel` on the arrays of the :func:`address_table` ``table``."""
    x, flags, fp, ip, ddq = _arrays(table)
    return physics_kernel(mode, x, flags, fp, ip, ddq)


@numba.njit(cache=True)
def actuate_kernel_at(command: np.ndarray, table: np.ndarray) -> int:
    """:func:`actuate_kernel` of ``command`` on the arrays of the :func:`address_table`."""
    x, flags, fp, ip, _ = _arrays(table)
    return actuate_kernel(command, x, flags, fp, ip)


#: The Numba signatures the simulator calls :func:`physics_kernel_at` and
#: :func:`actuate_kernel_at` with; the command may have any strides.
PHYSICS_AT_SIGNATURE = "int64(int64, int64[::1])"
ACTUATE_AT_SIGNATURE = "int64(float64[:], int64[::1])"


def direct_kernels():
    """The compiled functions of :func:`physics_kernel_at` and :func:`actuate_kernel_at`.

    Numba's dispatcher matches a call's argument types to a compiled version before it runs it,
    about 0.17 us, a fifth of a kernel call. The function ``compile`` returns skips that, and
    converts its arguments as the signature says without checking them: call the physics one
    only with a Python int mode and an :func:`address_table`, the actuator one only with a 1-D
    float64 command of ``n_actuators`` (any strides) and the table (a wrong type is read as the
    right one).
    """
    return (
        physics_kernel_at.compile(PHYSICS_AT_SIGNATURE),
        actuate_kernel_at.compile(ACTUATE_AT_SIGNATURE),
    )
