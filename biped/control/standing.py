"""Standing in double support under virtual springs: the illusion of virtual model control.

A vertical spring-damper between the ground and the hip (with the weight as feed-forward), a
horizontal one holding the hip over the feet and a rotational one holding the body upright. If the
transform is right, the robot moves like a mass on that spring: natural frequency ``sqrt(k / m)``,
damping ratio ``b / (2 sqrt(k m))``.
"""

from __future__ import annotations

import math

import numpy as np

from biped.control.ankle import AnkleControl
from biped.control.components import LinearSpringDamper, RotationalSpringDamper
from biped.control.double_support import split_wrench
from biped.robots.robot import Robot
from biped.robots.specs import SpringFlamingoSpec


class StandingVMC:
    """Double-support VMC of a planar biped: height, horizontal position and pitch springs.

    Parameters
    ----------
    robot : Robot
        A planar Spring-Flamingo-like robot.
    height : LinearSpringDamper
        Vertical component; its feed-forward should be the weight.
    horizontal : LinearSpringDamper
        Holds the hip at ``x_desired_m``.
    pitch : RotationalSpringDamper
        Holds the body at pitch 0.
    hip_height_m, x_desired_m : float
        Set points (m); change them at any time.

    Attributes
    ----------
    wrench : numpy.ndarray
        (3,) the last body wrench (F_x, F_z, M_y).
    """

    def __init__(
        self,
        robot: Robot,
        height: LinearSpringDamper,
        horizontal: LinearSpringDamper,
        pitch: RotationalSpringDamper,
        hip_height_m: float = 0.82,
        x_desired_m: float = 0.0,
    ) -> None:
        if not (robot.planar and isinstance(robot.spec, SpringFlamingoSpec)):
            raise ValueError(
                f"StandingVMC needs a planar Spring-Flamingo-like robot, got {robot.name!r}"
            )
        spec = robot.spec
        self.robot = robot
        self.height = height
        self.horizontal = horizontal
        self.pitch = pitch
        self.hip_height_m = hip_height_m
        self.x_desired_m = x_desired_m
        self.l1 = spec.thigh_length_m
        self.l2 = spec.shin_length_m
        self.sole_m = spec.sole_below_ankle_m
        self.ankle = AnkleControl(0.0, spec.toe_ahead_of_ankle_m, spec.heel_behind_ankle_m, 0.01)
        names = robot.actuated_joints
        self._act = [
            [names.index(f"{s}_{j}") for j in ("hip", "knee", "ankle")] for s in ("left", "right")
        ]
        self._q_leg = [robot.joint_q_index(f"{s}_hip") for s in ("left", "right")]
        self._points = [robot.contact_points_of(s) for s in ("left", "right")]
        self._limit = robot.torque_limit_nm
        self.tau_nm = np.zeros(len(names))
        self.wrench = np.zeros(3)

    def control(
        self, t_s: float, q: np.ndarray, v: np.ndarray, point_force_n: np.ndarray
    ) -> np.ndarray:
        """Joint torques (n_act,) from the sensors."""
        pitch = float(q[2])
        legs = []
        for leg in (0, 1):
            i = self._q_leg[leg]
            th1 = pitch + float(q[i])
            th2 = th1 + float(q[i + 1])
            x = self.l1 * math.sin(th1) + self.l2 * math.sin(th2)
            z = self.l1 * math.cos(th1) + self.l2 * math.cos(th2)
            load = float(sum(point_force_n[p, 2] for p in self._points[leg]))
            legs.append((th1, th2, x, z, load))
        z_hip = 0.5 * (legs[0][3] + legs[1][3]) + self.sole_m
        fx = self.horizontal.force(float(q[0]), float(v[0]), self.x_desired_m)
        fz = self.height.force(z_hip, float(v[1]), self.hip_height_m)
        my = self.pitch.moment(pitch, float(v[2]), 0.0)
        self.wrench[:] = (fx, fz, my)
        fl = split_wrench(
            -legs[0][3],
            legs[0][2],
            -1.0,
            -legs[1][3],
            legs[1][2],
            -1.0,
            fx,
            fz,
            my,
            0.5,
            0.0,
            0.0,
            1e-4,
        )
        shares = (fl, (fx - fl[0], fz - fl[1], my - fl[2]))
        for leg in (0, 1):
            th1, th2, x, z, load = legs[leg]
            f0, f1, f2 = shares[leg]
            tau_a = -z * f0 + x * f1 - f2
            tau_k = -self.l1 * math.cos(th1) * f0 + self.l1 * math.sin(th1) * f1 - f2
            ia = self._act[leg]
            self.tau_nm[ia[0]] = -f2
            self.tau_nm[ia[1]] = tau_k
            self.tau_nm[ia[2]] = self.ankle.clip_nm(tau_a, load)
        np.clip(self.tau_nm, -self._limit, self._limit, out=self.tau_nm)
        return self.tau_nm
