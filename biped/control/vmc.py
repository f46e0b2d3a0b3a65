"""The generic virtual model control transform, from Pinocchio frame Jacobians.

A virtual component between frame A (say the body) and frame B (say the stance foot) pulls A with
a wrench ``W`` and B with ``-W``. The joints between the two frames produce the same effect with

    tau = J_rel^T W,        J_rel = J_A(P) - J_B(P)

where ``J_A(P)`` and ``J_B(P)`` map the joint velocities to the twists of A and of B, both taken at
the same point P (the origin of A) and expressed in world-aligned axes. ``J_rel`` maps joint
velocities to the twist of A relative to B; its columns for the base joints vanish (moving the
whole robot moves both frames alike), so ``tau`` needs no base force: the wrench is internal.

This is the slow, general path (it calls Pinocchio from Python). Spring Flamingo's controller uses
the closed form of :mod:`biped.control.planar_leg`; the tests hold the two to 1e-10.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from biped.robots.robot import Robot

#: Rows of a 6D twist (linear x, y, z, angular x, y, z) that a planar (x-z) robot uses.
PLANAR_ROWS = (0, 2, 4)


def _skew(r: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


class FrameVMC:
    """The VMC transform between two frames of a robot.

    Parameters
    ----------
    robot : Robot
        The robot.
    frame_a : str
        The frame the wrench acts on (for example ``"body"``); the wrench's point is its origin.
    frame_b : str
        The frame that takes the reaction (for example ``"left_foot"``).
    """

    def __init__(self, robot: Robot, frame_a: str, frame_b: str) -> None:
        self.robot = robot
        self.model = robot.model
        self.data = self.model.createData()
        self.frame_a = robot.frame_id(frame_a)
        self.frame_b = robot.frame_id(frame_b)
        self.rows = PLANAR_ROWS if robot.planar else tuple(range(6))

    def relative_jacobian(self, q: np.ndarray) -> np.ndarray:
        """``J_rel``: joint velocities to the twist of frame A relative to frame B.

        Returns
        -------
        numpy.ndarray
            Shape (3, nv) for planar robots (rows x, z, pitch), (6, nv) otherwise (linear, then
            angular), world-aligned axes, linear velocity of the point at frame A's origin.
        """
        model, data = self.model, self.data
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        J_a = pin.getFrameJacobian(model, data, self.frame_a, frame)
        J_b = pin.getFrameJacobian(model, data, self.frame_b, frame).copy()
        r = data.oMf[self.frame_a].translation - data.oMf[self.frame_b].translation
        # v_P = v_B + w x r = v_B - r x w: frame B's Jacobian moved to A's origin.
        J_b[:3] -= _skew(r) @ J_b[3:]
        return (J_a - J_b)[list(self.rows)]

    def torques(self, q: np.ndarray, wrench: np.ndarray) -> np.ndarray:
        """Generalized forces ``J_rel^T W`` (nv,) that exert ``wrench`` on frame A.

        ``wrench`` is (F_x, F_z, M_y) for planar robots, (F, M) in world axes at frame A's origin
        otherwise. The entries of the base joints are zero up to rounding.
        """
        return self.relative_jacobian(q).T @ np.asarray(wrench, dtype=float)

    def actuated_torques(self, q: np.ndarray, wrench: np.ndarray) -> np.ndarray:
        """:meth:`torques` restricted to the actuated joints, in ``robot.actuated_joints`` order."""
        return self.torques(q, wrench)[self.robot.actuated_v_index]
