"""The modes of a 3D biped standing on both feet under virtual body springs, the feet held still.

With both feet fixed to the ground, the body's pose is the whole configuration: six numbers,
``x = (p, theta)``, the body origin's position and a small rotation vector, both in world axes,
and each leg follows by inverse kinematics. The VMC transform ``tau = J^T W`` does the virtual
work ``W . (dp, dtheta)`` on that pose, so the body feels the virtual wrench ``W`` exactly; the
legs add only their inertia and their weight. Linearised about a standing posture::

    M_b x'' + D x' + (K + K_g) x = 0

with ``M_b = T^T M T`` the mass matrix the body drives (``M`` Pinocchio's joint-space mass
matrix, ``T`` the map from the body's velocity to all joint velocities with the feet held), ``K_g``
the Hessian of the robot's potential energy in ``x`` (gravity on the trunk above its origin, and
on the legs as they fold), and ``K``, ``D`` the virtual springs and dampers on each axis. Its
eigenvalues are the modes that a standing robot rings in: each one's natural frequency ``|lambda|``
and damping ratio ``-Re(lambda) / |lambda|``.

What the single-axis estimate ``sqrt((k - m_b g h_b) / (I_xx + m_b h_b^2))`` (the trunk alone,
turning about its origin) leaves out, this keeps: the legs that move with the trunk (near
straight knees, a hip's vertical motion takes large joint rates), and the coupling of roll with
the sideways and yaw motion of the origin, whose own springs and dampers then act on the mode.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from biped.robots.robot import Robot

#: The six body coordinates, in the order of ``x``.
AXES = ("x", "y", "z", "roll", "pitch", "yaw")
_LEG_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
_SIDES = ("left", "right")


@dataclass(frozen=True)
class StandingMode:
    """One mode of the linearised standing robot.

    Attributes
    ----------
    natural_frequency_radps : float
        ``|lambda|`` (rad/s).
    damping_ratio : float
        ``-Re(lambda) / |lambda|``.
    eigenvalue : complex
        ``lambda`` (1/s), the one with positive imaginary part.
    shape : numpy.ndarray
        (6,) complex displacement of the body coordinates :data:`AXES` (m, rad), scaled so that
        its largest entry in kinetic-energy terms is 1.
    """

    natural_frequency_radps: float
    damping_ratio: float
    eigenvalue: complex
    shape: np.ndarray


class FeetFixedBody:
    """The body's pose as the coordinates of a robot standing with both feet held still.

    Parameters
    ----------
    robot : Robot
        A 3D biped whose legs are M2's six joints (``{side}_hip_yaw`` ... ``{side}_ankle_roll``),
        each ending in a ``{side}_sole`` frame.
    q : numpy.ndarray
        (nq,) the standing configuration about which the pose is measured; its soles stay where
        they are in it.
    """

    def __init__(self, robot: Robot, q: np.ndarray) -> None:
        if robot.planar:
            raise ValueError(f"FeetFixedBody needs a 3D robot, got the planar {robot.name!r}")
        self.robot = robot
        self.model = robot.model
        self.data = self.model.createData()
        self.q0 = np.array(q, dtype=float)
        self._soles = [robot.frame_id(f"{side}_sole") for side in _SIDES]
        self._v_cols = [[robot.joint_v_index(f"{s}_{j}") for j in _LEG_JOINTS] for s in _SIDES]
        self._q_cols = [[robot.joint_q_index(f"{s}_{j}") for j in _LEG_JOINTS] for s in _SIDES]
        pin.framesForwardKinematics(self.model, self.data, self.q0)
        self._sole_targets = [self.data.oMf[f].copy() for f in self._soles]

    def configuration(self, x: np.ndarray, tolerance: float = 1e-13) -> np.ndarray:
        """The configuration (nq,) with the body moved by ``x`` (6,) and the soles unmoved.

        ``x`` is ``(dp, dtheta)``: the origin's displacement and a rotation vector applied on
        the left (world axes). Each leg is solved by Newton's method on its sole's placement.

        Raises
        ------
        ValueError
            If a leg cannot reach its sole (Newton does not converge in 50 iterations).
        """
        model, data = self.model, self.data
        q = self.q0.copy()
        R0 = pin.Quaternion(self.q0[6], self.q0[3], self.q0[4], self.q0[5]).toRotationMatrix()
        quat = pin.Quaternion(pin.exp3(np.asarray(x[3:6], dtype=float)) @ R0)
        q[0:3] = self.q0[0:3] + x[0:3]
        q[3:7] = (quat.x, quat.y, quat.z, quat.w)
        for _ in range(50):
            pin.forwardKinematics(model, data, q)
            pin.updateFramePlacements(model, data)
            worst = 0.0
            for frame, target, v_cols, q_cols in zip(
                self._soles, self._sole_targets, self._v_cols, self._q_cols, strict=True
            ):
                error = pin.log6(data.oMf[frame].actInv(target)).vector
                J = pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL)[:, v_cols]
                q[q_cols] += np.linalg.solve(J, error)
                worst = max(worst, float(np.abs(error).max()))
            if worst < tolerance:
                return q
        raise ValueError(f"the legs cannot keep their soles with the body moved by x = {x}")

    def velocity_map(self, q: np.ndarray) -> np.ndarray:
        """``T`` (nv, 6): all joint velocities from the body's ``(dp/dt, omega)``, world axes.

        The free flyer's velocity is the origin's, in the body frame (``R^T``); each leg's joint
        velocities keep its sole's twist at zero: ``v_leg = -J_leg^-1 J_base v_base``.
        """
        model, data = self.model, self.data
        R = pin.Quaternion(q[6], q[3], q[4], q[5]).toRotationMatrix()
        T = np.zeros((model.nv, 6))
        T[0:3, 0:3] = R.T
        T[3:6, 3:6] = R.T
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        for frame, v_cols in zip(self._soles, self._v_cols, strict=True):
            J = pin.getFrameJacobian(model, data, frame, pin.LOCAL)
            T[v_cols] = -np.linalg.solve(J[:, v_cols], J[:, 0:6] @ T[0:6])
        return T

    def mass_matrix(self) -> np.ndarray:
        """``M_b = T^T M T`` (6, 6) at the standing configuration (kg, kg m, kg m^2)."""
        M = pin.crba(self.model, self.data, self.q0)
        M = np.triu(M) + np.triu(M, 1).T
        T = self.velocity_map(self.q0)
        return T.T @ M @ T

    def potential_energy_j(self, x: np.ndarray) -> float:
        """The robot's potential energy (J) with the body moved by ``x``."""
        q = self.configuration(x)
        com = pin.centerOfMass(self.model, self.data, q)
        return float(-self.robot.total_mass_kg * self.model.gravity.linear @ com)

    def gravity_stiffness(self, step: float = 1e-3) -> np.ndarray:
        """``K_g`` (6, 6): the Hessian of the potential energy in ``x``, central differences."""
        K = np.zeros((6, 6))
        eye = np.eye(6) * step
        V = self.potential_energy_j
        for i in range(6):
            for j in range(i, 6):
                a, b = eye[i], eye[j]
                K[i, j] = K[j, i] = (V(a + b) - V(a - b) - V(b - a) + V(-a - b)) / (4 * step**2)
        return K


def standing_modes(
    body: FeetFixedBody, stiffness: np.ndarray, damping: np.ndarray
) -> list[StandingMode]:
    """The underdamped modes of ``M_b x'' + D x' + (K + K_g) x = 0``, slowest first.

    Parameters
    ----------
    body : FeetFixedBody
        The robot and its standing configuration.
    stiffness, damping : numpy.ndarray
        (6,) the virtual springs (N/m, N m/rad) and dampers (N s/m, N m s/rad) on
        :data:`AXES`, or (6, 6) matrices.
    """
    K = _as_matrix(stiffness, "stiffness") + body.gravity_stiffness()
    D = _as_matrix(damping, "damping")
    M = body.mass_matrix()
    A = np.block([[np.zeros((6, 6)), np.eye(6)], [-np.linalg.solve(M, K), -np.linalg.solve(M, D)]])
    eigenvalues, vectors = np.linalg.eig(A)
    modes = []
    energy_scale = np.sqrt(np.diag(M))
    for lam, vec in zip(eigenvalues, vectors.T, strict=True):
        if lam.imag <= 0.0:
            continue
        shape = vec[:6]
        shape = shape / shape[int(np.argmax(np.abs(shape) * energy_scale))]
        wn = abs(lam)
        modes.append(StandingMode(float(wn), float(-lam.real / wn), complex(lam), shape))
    return sorted(modes, key=lambda m: m.natural_frequency_radps)


def dominant_mode(body: FeetFixedBody, modes: list[StandingMode], axis: str) -> StandingMode:
    """The mode whose kinetic energy lies most in ``axis`` (one of :data:`AXES`)."""
    if axis not in AXES:
        raise ValueError(f"axis must be one of {', '.join(AXES)}, got {axis!r}")
    k = AXES.index(axis)
    scale = np.diag(body.mass_matrix())
    if not modes:
        raise ValueError("no underdamped mode to choose from")

    def share(mode: StandingMode) -> float:
        energy = np.abs(mode.shape) ** 2 * scale
        return float(energy[k] / energy.sum())

    return max(modes, key=share)


def _as_matrix(values: np.ndarray, name: str) -> np.ndarray:
    a = np.asarray(values, dtype=float)
    if a.shape == (6,):
        a = np.diag(a)
    if a.shape != (6, 6) or not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be 6 finite numbers or a finite 6x6 matrix, got {values!r}")
    return a
