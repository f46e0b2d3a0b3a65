"""Standing in double support under virtual springs, in 3D: the illusion of VMC about the roll axis.

The 3D twin of :mod:`biped.control.standing`: spring-dampers hold the body origin at a point (x, y
and height, the weight as feed-forward) and the body upright (roll, pitch, yaw). The wrench is
shared between the two stance legs by
:func:`~biped.control.turkey3d.split_wrench_spatial`, the ankle roll torques held near zero and
the ankle pitch torques near half the pitch moment that only they can carry, and turned into
torques by ``J^T`` (:class:`~biped.control.spatial_leg.LegPairSensing`). If the transform is right,
the body feels just the virtual components: with the feet held still, it moves in the modes of
:mod:`biped.control.standing_modes` (the springs and dampers, the body's inertia with the legs that
follow it, gravity). Roll is not a single-axis oscillator about the body origin: the legs add
a third to the trunk's roll inertia, and roll couples with the sideways and yaw motion of the
origin (``tests/tasks/test_vmc_check3d.py``).

Each foot is asked only for what it can hold, as in
:class:`~biped.control.turkey3d.TurkeyWalking3D`: its hip yaw torque within what its contact
points hold by friction about the vertical (the excess shared to the other foot), its ankle
torques within what keeps the centre of pressure on the sole, and its ankle pitch torque its
share by load of the pitch moment the ankles carry. Without these, displaced 0.03 rad along the
roll mode, the lighter foot tipped onto an edge, spun and the simulation blew up
(``tests/control/test_standing3d.py``).
"""

from __future__ import annotations

import numpy as np

from biped.control.components import LinearSpringDamper, RotationalSpringDamper
from biped.control.spatial_leg import (
    LegPairSensing,
    SoleRectangle,
    ankle_torque_bounds_into,
    base_rotation_into,
)
from biped.control.turkey3d import LEG_JOINTS, SIDES, split_wrench_spatial
from biped.control.turkey3d_kernel import yaw_friction_cap_nm
from biped.robots.robot import Robot
from biped.robots.specs import M2Spec

#: Tie-break of the double-support split (m^2): small enough that the ankles get what they are
#: asked for, large enough that no internal yaw moment is spent on the last newton metre (with
#: 1e-3 a roll of 0.02 rad wound up the hip yaw joints until the lighter foot spun).
SPLIT_EPS = 1e-2

#: ``mu`` of the yaw friction bound, as :class:`~biped.control.turkey3d.Turkey3DParameters`'
#: ``yaw_friction_coefficient``: the simulator's is 0.7, less leaves a margin for the contact
#: points' share of the horizontal force.
YAW_FRICTION_COEFFICIENT = 0.4

#: The centre of pressure is kept this far inside the sole's edges (m), as in
#: :class:`~biped.control.turkey3d.Turkey3DParameters`.
COP_MARGIN_M = 0.01


def share_yaw_within_friction(
    yaw_row_left: np.ndarray,
    yaw_row_right: np.ndarray,
    wrench: np.ndarray,
    wrench_left: np.ndarray,
    cap_left_nm: float,
    cap_right_nm: float,
) -> np.ndarray:
    """The left share ``W_L`` (6,) moved so that each hip yaw torque is within its foot's cap.

    ``yaw_row_*`` (6,) are the hip yaw rows of each leg's ``J^T`` (hip yaw torque ``= row . W_i``),
    ``wrench`` the body's, ``wrench_left`` the split's left share (``W_R = W - W_L``) and
    ``cap_*_nm`` what each foot holds by friction about the vertical. Beyond its cap, a foot
    spins: the excess yaw moment ``M_z`` is moved to the other leg, as far as its own cap
    allows; what neither foot can hold is dropped (the hip yaw torques clipped), so that the
    body's yaw moment is short rather than a foot spinning. Within both caps ``W_L`` is returned
    unchanged.
    """
    out = wrench_left.copy()
    tau_l = float(yaw_row_left @ out)
    tau_r = float(yaw_row_right @ (wrench - out))
    if abs(tau_l) <= cap_left_nm and abs(tau_r) <= cap_right_nm:
        return out
    # Moving delta of M_z from the right leg to the left: tau_l += a delta, tau_r -= b delta.
    a, b = float(yaw_row_left[5]), float(yaw_row_right[5])
    if abs(a) < 1e-9 or abs(b) < 1e-9:
        return out
    # The moves that keep each foot within its bound are an interval each; take the move
    # nearest 0 in both. Between them (neither foot holds its part) both hip yaw torques end
    # beyond their caps on the side of the need, and the clip drops the rest.
    low_l, high_l = sorted(((-cap_left_nm - tau_l) / a, (cap_left_nm - tau_l) / a))
    low_r, high_r = sorted(((tau_r - cap_right_nm) / b, (tau_r + cap_right_nm) / b))
    low, high = max(low_l, low_r), min(high_l, high_r)
    delta = min(max(0.0, low), high) if low <= high else 0.5 * (low + high)
    out[5] += delta
    return out


class Standing3D:
    """Double-support VMC of a 3D biped of M2's structure.

    Parameters
    ----------
    robot : Robot
        A 3D M2-like robot.
    height, horizontal : LinearSpringDamper
        The vertical component (its feed-forward the weight) and the one that holds the body
        origin over ``(x_desired_m, y_desired_m)`` (both horizontal axes).
    roll, pitch, yaw : RotationalSpringDamper
        Attitude components, set points 0.
    hip_height_m, x_desired_m, y_desired_m : float
        Set points (m).
    yaw_friction_coefficient : float
        ``mu`` of the bound on each hip's yaw torque, ``mu sum_i N_i |r_i - r_cop|`` over its
        foot's contact points (:func:`~biped.control.turkey3d_kernel.yaw_friction_cap_nm`, as
        :class:`~biped.control.turkey3d.TurkeyWalking3D`); the excess goes to the other foot
        (:func:`share_yaw_within_friction`). In (0, 2].

    Attributes
    ----------
    wrench : numpy.ndarray
        (6,) the last body wrench (F, M), world axes, at the body origin.
    yaw_cap_nm : numpy.ndarray
        (2,) the last tick's bound on each hip's yaw torque, left and right (N m).
    """

    def __init__(
        self,
        robot: Robot,
        height: LinearSpringDamper,
        horizontal: LinearSpringDamper,
        roll: RotationalSpringDamper,
        pitch: RotationalSpringDamper,
        yaw: RotationalSpringDamper,
        hip_height_m: float = 0.92,
        x_desired_m: float = 0.0,
        y_desired_m: float = 0.0,
        yaw_friction_coefficient: float = YAW_FRICTION_COEFFICIENT,
    ) -> None:
        if not 0.0 < yaw_friction_coefficient <= 2.0:
            raise ValueError(
                f"yaw_friction_coefficient must be in (0, 2], got {yaw_friction_coefficient!r}"
            )
        if robot.planar or not isinstance(robot.spec, M2Spec):
            raise ValueError(f"Standing3D needs a 3D M2-like robot, got {robot.name!r}")
        self.robot = robot
        self.height, self.horizontal = height, horizontal
        self.roll, self.pitch, self.yaw = roll, pitch, yaw
        self.hip_height_m = hip_height_m
        self.x_desired_m, self.y_desired_m = x_desired_m, y_desired_m
        self.sensing = LegPairSensing(robot)
        names = robot.actuated_joints
        self._act = [[names.index(f"{s}_{j}") for j in LEG_JOINTS] for s in SIDES]
        self._limit = robot.torque_limit_nm
        self.yaw_friction_coefficient = yaw_friction_coefficient
        points = [list(robot.contact_points_of(s)) for s in SIDES]
        #: Each foot's contact points in the sole plane (n, 2), for the friction torque.
        self._point_xy = [
            np.array([robot.contact_points[i].local_position_m[:2] for i in points[k]])
            for k in range(2)
        ]
        #: The last tick's yaw friction cap of each foot (N m).
        self.yaw_cap_nm = np.zeros(2)
        self._sole = SoleRectangle.from_spec(robot.spec).array
        self._bounds = np.zeros(4)
        self.tau_nm = np.zeros(len(names))
        self.wrench = np.zeros(6)
        self._R = np.zeros((3, 3))

    def control(
        self, t_s: float, q: np.ndarray, v: np.ndarray, point_force_n: np.ndarray
    ) -> np.ndarray:
        """Joint torques (n_act,) from the sensors."""
        body, legs, rows = self.sensing.sense(q, v, point_force_n)
        roll, pitch, yaw = (float(body[name][0]) for name in ("roll_rad", "pitch_rad", "yaw_rad"))
        R = self._R
        base_rotation_into(q, self.sensing.quat_index, R)
        lin = R @ v[0:3]
        omega = R @ v[3:6]
        base = q[0:3]
        z = 0.5 * float(legs["body_above_sole_m"].sum())
        W = self.wrench
        W[0] = self.horizontal.force(float(base[0]), lin[0], self.x_desired_m)
        W[1] = self.horizontal.force(float(base[1]), lin[1], self.y_desired_m)
        W[2] = self.height.force(z, lin[2], self.hip_height_m)
        W[3] = self.roll.moment(roll, omega[0], 0.0)
        W[4] = self.pitch.moment(pitch, omega[1], 0.0)
        W[5] = self.yaw.moment(yaw, omega[2], 0.0)
        C_l = np.ascontiguousarray(rows[0, 4:6])
        C_r = np.ascontiguousarray(rows[1, 4:6])
        # With the feet side by side the ankle pitch axes nearly coincide: the pitch moment
        # about them (the body's, and F_x times the height) only the ankles can carry, and
        # their sum is fixed. Zero targets would be out of reach, and the split would chase
        # them with internal yaw moments through the slightly tilted ankle axes until a foot
        # spins; each ankle is asked for its foot's share of the sum instead, by load (half of
        # it on a foot that carries a quarter of the weight tips that foot onto an edge, where
        # it holds no yaw), the roll ankles for zero.
        load_l = float(legs[0]["foot_load_n"])
        load_r = float(legs[1]["foot_load_n"])
        share_l = load_l / (load_l + load_r) if load_l + load_r > 1.0 else 0.5
        share_l = min(max(share_l, 0.0), 1.0)
        ankle_pitch_nm = 0.5 * float((C_l[0] + C_r[0]) @ W)
        wanted_l = np.array([share_l * ankle_pitch_nm, 0.0])
        wanted_r = np.array([(1.0 - share_l) * ankle_pitch_nm, 0.0])
        W_left = split_wrench_spatial(C_l, C_r, W, 0.5, wanted_l, wanted_r, SPLIT_EPS)
        caps = self.yaw_cap_nm
        for leg in (0, 1):
            caps[leg] = yaw_friction_cap_nm(
                point_force_n,
                self.sensing.foot_points[leg],
                self._point_xy[leg],
                float(legs[leg]["foot_load_n"]),
                self.yaw_friction_coefficient,
                0.0,
            )
        W_left = share_yaw_within_friction(
            rows[0, 0], rows[1, 0], W, W_left, float(caps[0]), float(caps[1])
        )
        for leg, Wi in ((0, W_left), (1, W - W_left)):
            t6 = rows[leg] @ Wi
            t6[0] = min(max(t6[0], -caps[leg]), caps[leg])
            g = legs[leg]
            b = self._bounds
            ankle_torque_bounds_into(
                float(g["foot_load_n"]),
                float(g["ground_force_x_n"]),
                float(g["ground_force_y_n"]),
                float(g["ankle_roll_rad"]),
                self._sole,
                COP_MARGIN_M,
                b,
            )
            t6[4] = min(max(t6[4], b[0]), b[1])
            t6[5] = min(max(t6[5], b[2]), b[3])
            for j, k in enumerate(self._act[leg]):
                self.tau_nm[k] = t6[j]
        np.clip(self.tau_nm, -self._limit, self._limit, out=self.tau_nm)
        return self.tau_nm
