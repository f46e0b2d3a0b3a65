"""The per-step arithmetic of the MuJoCo adapter (:mod:`biped.dynamics.mujoco_engine`), in Numba.

Between two MuJoCo calls the adapter computes a handful of numbers on arrays of four to six
rows: the knees' soft-stop torques, the points' depths under our terrain, the world force on each
foot point from MuJoCo's contacts, the feet's touchdowns and lift-offs. In NumPy each of these is
a few small-array operations of microseconds each, which cost more than MuJoCo's own step; here
each is one compiled loop. ``tests/dynamics/test_mujoco_kernel.py`` checks every kernel against a
plain-Python twin (and the contact forces against ``mujoco.mj_contactForce``).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from biped.dynamics.terrain import terrain_depth_normal

#: :func:`state_status` codes.
STATE_OK, STATE_NOT_FINITE, STATE_BLEW_UP = 0, 1, 2


@numba.njit(cache=True)
def state_status(q: np.ndarray, v: np.ndarray, blow_up_speed: float) -> int:
    """:data:`STATE_OK`, :data:`STATE_NOT_FINITE` (a NaN or inf in q or v) or
    :data:`STATE_BLEW_UP` (a speed beyond ``blow_up_speed``, m/s or rad/s)."""
    for x in q:
        if not math.isfinite(x):
            return STATE_NOT_FINITE
    status = STATE_OK
    for x in v:
        if not math.isfinite(x):
            return STATE_NOT_FINITE
        if abs(x) > blow_up_speed:
            status = STATE_BLEW_UP
    return status


@numba.njit(cache=True)
def soft_stop_forces(
    qpos: np.ndarray,
    qvel: np.ndarray,
    stop_index: np.ndarray,
    stop_params: np.ndarray,
    qfrc: np.ndarray,
) -> None:
    """Set ``qfrc`` (nv,) to the joints' soft-stop torques (N m) and nothing else.

    Row i of ``stop_index`` (n, 2) is a stop's joint's (qpos, qvel) address, of ``stop_params``
    (n, 4) its (lower_rad, upper_rad, stiffness_nm_per_rad, damping_nms_per_rad): beyond a limit
    a spring-damper pushes back, never pulls (our :class:`~biped.robots.robot.SoftStop` law).
    """
    qfrc[:] = 0.0
    for i in range(stop_index.shape[0]):
        iq, iv = stop_index[i, 0], stop_index[i, 1]
        lo, hi, k, b = stop_params[i, 0], stop_params[i, 1], stop_params[i, 2], stop_params[i, 3]
        angle, rate = qpos[iq], qvel[iv]
        if angle < lo:
            qfrc[iv] += max(k * (lo - angle) - b * rate, 0.0)
        elif angle > hi:
            qfrc[iv] += min(k * (hi - angle) - b * rate, 0.0)


@numba.njit(cache=True)
def ground_depths(
    positions: np.ndarray, x_knots: np.ndarray, z_knots: np.ndarray, depths: np.ndarray
) -> float:
    """Each point's depth in the terrain (m, > 0 in the ground), our contact law's
    (:func:`~biped.dynamics.terrain.terrain_depth_normal`: along the normal, ``(h(x) - z) n_z``,
    and near a riser the distance to the nearest surface), into ``depths`` (n,); return the
    deepest. MuJoCo's own contact keeps no anchor, so every point is taken as at touchdown
    (the nearest surface, no tracked one)."""
    deepest = -np.inf
    for i in range(positions.shape[0]):
        depths[i] = terrain_depth_normal(
            x_knots, z_knots, positions[i, 0], positions[i, 2], 0.0, 0.0, 0
        )[0]
        deepest = max(deepest, depths[i])
    return deepest


@numba.njit(cache=True)
def contact_point_forces(
    geoms: np.ndarray,
    efc_address: np.ndarray,
    frames: np.ndarray,
    efc_force: np.ndarray,
    geom_point: np.ndarray,
    forces: np.ndarray,
    in_contact: np.ndarray,
) -> None:
    """The world force of MuJoCo's contacts on each point, into ``forces`` (n, 3), N.

    ``geoms`` (ncon, 2) are the contacts' geom pairs, ``efc_address`` (ncon,) their first
    constraint rows, ``frames`` (ncon, 9) their frames (rows: normal from geom1 to geom2, then
    the tangents), ``efc_force`` the constraint forces; with an elliptic cone a contact's force
    in its frame is ``efc_force[address : address + 3]`` (what ``mj_contactForce`` returns). It
    acts on geom2 and, reversed, on geom1; ``geom_point[g]`` is the point of geom g (-1: none).
    Points with a contact get ``in_contact`` 1, the others 0 and a zero force.
    """
    forces[:] = 0.0
    in_contact[:] = 0
    for c in range(geoms.shape[0]):
        a = efc_address[c]
        f0, f1, f2 = efc_force[a], efc_force[a + 1], efc_force[a + 2]
        for side in range(2):
            point = geom_point[geoms[c, side]]
            if point < 0:
                continue
            sign = 1.0 if side == 1 else -1.0
            for j in range(3):
                world = frames[c, j] * f0 + frames[c, 3 + j] * f1 + frames[c, 6 + j] * f2
                forces[point, j] += sign * world
            in_contact[point] = 1


@numba.njit(cache=True)
def foot_events(
    in_contact: np.ndarray,
    forces: np.ndarray,
    foot_of: np.ndarray,
    foot_force: np.ndarray,
    foot_contact: np.ndarray,
    touchdowns: np.ndarray,
    liftoffs: np.ndarray,
    body_contact: np.ndarray,
) -> None:
    """Each foot's force and contact, its touchdowns and lift-offs, and the body contacts.

    ``foot_of[i]`` is point i's foot (0 left, 1 right) or -1 for a body point (knee, trunk).
    A foot touches when any of its points does; a touchdown is a foot that touches now and did
    not before (added to ``touchdowns``), a lift-off the reverse. ``body_contact[0]`` counts the
    body points that touch.
    """
    foot_force[:] = 0.0
    now0, now1, on_body = 0, 0, 0
    for i in range(in_contact.shape[0]):
        if in_contact[i] == 0:
            continue
        foot = foot_of[i]
        if foot < 0:
            on_body += 1
            continue
        for j in range(3):
            foot_force[foot, j] += forces[i, j]
        if foot == 0:
            now0 = 1
        else:
            now1 = 1
    for foot, now in ((0, now0), (1, now1)):
        if now == 1 and foot_contact[foot] == 0:
            touchdowns[foot] += 1
        elif now == 0 and foot_contact[foot] == 1:
            liftoffs[foot] += 1
        foot_contact[foot] = now
    body_contact[0] = on_body
