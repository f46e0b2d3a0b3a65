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
"""

from __future__ import annotations

import math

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
        self._tau = np.empty(6)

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
