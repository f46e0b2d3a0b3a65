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
"""

from __future__ import annotations

import numpy as np

from biped.control.components import LinearSpringDamper, RotationalSpringDamper
from biped.control.spatial_leg import LegPairSensing, base_rotation_into
from biped.control.turkey3d import LEG_JOINTS, SIDES, split_wrench_spatial
from biped.robots.robot import Robot
from biped.robots.specs import M2Spec

#: Tie-break of the double-support split (m^2): small enough that the ankles get what they are
#: asked for, large enough that no internal yaw moment is spent on the last newton metre (with
#: 1e-3 a roll of 0.02 rad wound up the hip yaw joints until the lighter foot spun).
SPLIT_EPS = 1e-2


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

    Attributes
    ----------
    wrench : numpy.ndarray
        (6,) the last body wrench (F, M), world axes, at the body origin.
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
    ) -> None:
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
        # spins; each ankle is asked for half the sum instead, the roll ankles for zero.
        ankle_pitch_nm = 0.25 * float((C_l[0] + C_r[0]) @ W)
        wanted = np.array([ankle_pitch_nm, 0.0])
        W_left = split_wrench_spatial(C_l, C_r, W, 0.5, wanted, wanted, SPLIT_EPS)
        for leg, Wi in ((0, W_left), (1, W - W_left)):
            t6 = rows[leg] @ Wi
            for j, k in enumerate(self._act[leg]):
                self.tau_nm[k] = t6[j]
        np.clip(self.tau_nm, -self._limit, self._limit, out=self.tau_nm)
        return self.tau_nm
