"""The fused physics kernel: everything of one physics step but ``pin.aba``, in one Numba call.

A step of semi-implicit Euler is: generalized forces at (q, v) [actuators, soft stops, ground
contact through J^T f], then ``a = aba(q, v, tau)`` in Pinocchio, then ``v += a dt`` and
``q = q (+) v dt``. Calling a Numba function costs about 0.06 us per argument, so the simulator's
arrays travel packed in five arrays whose layout :class:`KernelLayout` owns; the kernel unpacks
them into named slices and calls the small pure kernels of :mod:`kinematics`, :mod:`contact` and
:mod:`terrain`.

Modes are bit flags: ``INTEGRATE`` (advance q, v with the ``ddq`` from aba), ``PASSIVE`` (soft
stops and contact forces at the current state) and ``ACTUATE`` (actuator torques from the held
command, through the torque limit and the first-order lag), summed into ``tau_total``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from biped.dynamics.contact import contact_force
from biped.dynamics.kinematics import add_point_force, forward_kinematics, integrate, point_velocity
from biped.dynamics.terrain import terrain_height_normal

INTEGRATE = 1
PASSIVE = 2
ACTUATE = 4

OK = 0
NONFINITE_ACCELERATION = 1
NONFINITE_STATE = 2
DEEP_PENETRATION = 3
NONFINITE_COMMAND = 4
STATUS_MESSAGES = {
    NONFINITE_ACCELERATION: "the acceleration from aba is not finite",
    NONFINITE_STATE: "the state is not finite",
    DEEP_PENETRATION: "a contact point penetrated deeper than max_penetration_m",
    NONFINITE_COMMAND: "the torque command is not finite",
}

# Header of the integer parameters: sizes.
_NQ, _NV, _NJ, _NP, _NA, _NS, _NK = range(7)
_HEADER = 7


@dataclass(frozen=True)
class KernelLayout:
    """Sizes of the packed arrays; the order of their sections is fixed below and in the kernel."""

    nq: int
    nv: int
    n_joints: int
    n_points: int
    n_actuators: int
    n_stops: int
    n_knots: int

    # float state: q, v, tau_total, tau_passive, tau_cmd, tau_act, anchors, forces, positions,
    # velocities (3 per point), depth (1 per point), foot forces (2 x 3), oR, op (per joint)
    def state_slices(self) -> dict[str, slice]:
        sizes = [
            ("q", self.nq),
            ("v", self.nv),
            ("tau_total", self.nv),
            ("tau_passive", self.nv),
            ("tau_cmd", self.n_actuators),
            ("tau_act", self.n_actuators),
            ("anchors", 3 * self.n_points),
            ("point_force", 3 * self.n_points),
            ("point_position", 3 * self.n_points),
            ("point_velocity", 3 * self.n_points),
            ("depth", self.n_points),
            ("foot_force", 6),
            ("oR", 9 * self.n_joints),
            ("op", 3 * self.n_joints),
        ]
        return _slices(sizes)

    # int state: per-point contact flag; per-foot contact flag, touchdown and lift-off counts
    def flag_slices(self) -> dict[str, slice]:
        return _slices(
            [("contact", self.n_points), ("foot_contact", 2), ("touchdowns", 2), ("liftoffs", 2)]
        )

    def pack_ints(
        self, joint_type, parent, idx_q, idx_v, point_joint, point_foot, act_v, stop_q, stop_v
    ):
        header = [
            self.nq,
            self.nv,
            self.n_joints,
            self.n_points,
            self.n_actuators,
            self.n_stops,
            self.n_knots,
        ]
        parts = [
            header,
            joint_type,
            parent,
            idx_q,
            idx_v,
            point_joint,
            point_foot,
            act_v,
            stop_q,
            stop_v,
        ]
        return np.concatenate([np.asarray(p, dtype=np.int64).ravel() for p in parts])

    def pack_floats(self, dt, lag_alpha, contact, R, t, local, limits, stops, xk, zk):
        parts = [[dt, lag_alpha], contact, R, t, local, limits, stops, xk, zk]
        return np.concatenate([np.asarray(p, dtype=np.float64).ravel() for p in parts])


def _slices(sizes: list[tuple[str, int]]) -> dict[str, slice]:
    out = {}
    start = 0
    for name, n in sizes:
        out[name] = slice(start, start + n)
        start += n
    out["_size"] = slice(0, start)
    return out


@numba.njit(cache=True)
def physics_kernel(
    mode: int, x: np.ndarray, flags: np.ndarray, fp: np.ndarray, ip: np.ndarray, ddq: np.ndarray
) -> int:
    """Run the parts of a physics step named by ``mode``; return a status code (0 is OK)."""
    nq = ip[_NQ]
    nv = ip[_NV]
    nj = ip[_NJ]
    npt = ip[_NP]
    na = ip[_NA]
    ns = ip[_NS]
    nk = ip[_NK]
    o = _HEADER
    joint_type = ip[o : o + nj]
    o += nj
    parent = ip[o : o + nj]
    o += nj
    idx_q = ip[o : o + nj]
    o += nj
    idx_v = ip[o : o + nj]
    o += nj
    point_joint = ip[o : o + npt]
    o += npt
    point_foot = ip[o : o + npt]
    o += npt
    act_v = ip[o : o + na]
    o += na
    stop_q = ip[o : o + ns]
    o += ns
    stop_v = ip[o : o + ns]

    dt = fp[0]
    lag_alpha = fp[1]
    o = 2
    contact = fp[o : o + 6]
    o += 6
    place_R = fp[o : o + 9 * nj].reshape((nj, 3, 3))
    o += 9 * nj
    place_t = fp[o : o + 3 * nj].reshape((nj, 3))
    o += 3 * nj
    local = fp[o : o + 3 * npt].reshape((npt, 3))
    o += 3 * npt
    limits = fp[o : o + na]
    o += na
    stops = fp[o : o + 4 * ns].reshape((ns, 4))
    o += 4 * ns
    xk = fp[o : o + nk]
    o += nk
    zk = fp[o : o + nk]

    o = 0
    q = x[o : o + nq]
    o += nq
    v = x[o : o + nv]
    o += nv
    tau_total = x[o : o + nv]
    o += nv
    tau_passive = x[o : o + nv]
    o += nv
    tau_cmd = x[o : o + na]
    o += na
    tau_act = x[o : o + na]
    o += na
    anchors = x[o : o + 3 * npt].reshape((npt, 3))
    o += 3 * npt
    force = x[o : o + 3 * npt].reshape((npt, 3))
    o += 3 * npt
    pos = x[o : o + 3 * npt].reshape((npt, 3))
    o += 3 * npt
    vel = x[o : o + 3 * npt].reshape((npt, 3))
    o += 3 * npt
    depth = x[o : o + npt]
    o += npt
    foot_force = x[o : o + 6].reshape((2, 3))
    o += 6
    oR = x[o : o + 9 * nj].reshape((nj, 3, 3))
    o += 9 * nj
    op = x[o : o + 3 * nj].reshape((nj, 3))

    in_contact = flags[0:npt]
    foot_contact = flags[npt : npt + 2]
    touchdowns = flags[npt + 2 : npt + 4]
    liftoffs = flags[npt + 4 : npt + 6]

    if mode & INTEGRATE:
        for i in range(nv):
            if not math.isfinite(ddq[i]):
                return NONFINITE_ACCELERATION
            v[i] += dt * ddq[i]
        integrate(q, v, dt, joint_type, idx_q, idx_v)
        for i in range(nq):
            if not math.isfinite(q[i]):
                return NONFINITE_STATE
        for i in range(nv):
            if not math.isfinite(v[i]):
                return NONFINITE_STATE

    status = OK
    if mode & PASSIVE:
        tau_passive[:] = 0.0
        for s in range(ns):
            qi = q[stop_q[s]]
            qd = v[stop_v[s]]
            lo = stops[s, 0]
            hi = stops[s, 1]
            if qi < lo:
                t = stops[s, 2] * (lo - qi) - stops[s, 3] * qd
                tau_passive[stop_v[s]] += max(t, 0.0)
            elif qi > hi:
                t = stops[s, 2] * (hi - qi) - stops[s, 3] * qd
                tau_passive[stop_v[s]] += min(t, 0.0)
        forward_kinematics(q, joint_type, parent, idx_q, place_R, place_t, oR, op)
        foot_force[:, :] = 0.0
        now_left = 0
        now_right = 0
        for c in range(npt):
            j = point_joint[c]
            for r in range(3):
                pos[c, r] = (
                    op[j, r]
                    + oR[j, r, 0] * local[c, 0]
                    + oR[j, r, 1] * local[c, 1]
                    + oR[j, r, 2] * local[c, 2]
                )
            point_velocity(j, pos[c], v, joint_type, parent, idx_v, oR, op, vel[c])
            h, nx, nz = terrain_height_normal(xk, zk, pos[c, 0])
            flag, d = contact_force(
                pos[c], vel[c], h, nx, nz, contact, anchors[c], force[c], in_contact[c]
            )
            in_contact[c] = flag
            depth[c] = d
            if d > contact[5]:
                status = DEEP_PENETRATION
            if flag:
                add_point_force(j, pos[c], force[c], joint_type, parent, idx_v, oR, op, tau_passive)
                foot = point_foot[c]
                for r in range(3):
                    foot_force[foot, r] += force[c, r]
                if foot == 0:
                    now_left = 1
                else:
                    now_right = 1
        for foot, now in ((0, now_left), (1, now_right)):
            if now and not foot_contact[foot]:
                touchdowns[foot] += 1
            elif foot_contact[foot] and not now:
                liftoffs[foot] += 1
            foot_contact[foot] = now

    if mode & ACTUATE:
        for a in range(na):
            cmd = tau_cmd[a]
            if not math.isfinite(cmd):
                return NONFINITE_COMMAND
            lim = limits[a]
            if cmd > lim:
                cmd = lim
            elif cmd < -lim:
                cmd = -lim
            tau_act[a] += lag_alpha * (cmd - tau_act[a])

    if mode & (PASSIVE | ACTUATE):
        for i in range(nv):
            tau_total[i] = tau_passive[i]
        for a in range(na):
            tau_total[act_v[a]] += tau_act[a]
    return status
