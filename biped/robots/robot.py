"""The :class:`Robot`: a Pinocchio model with the names, contacts and limits a simulator needs."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from biped.robots.specs import RobotSpec


@dataclass(frozen=True)
class SoftStop:
    """A one-sided or two-sided joint stop: a spring-damper that acts only beyond a limit.

    Attributes
    ----------
    joint : str
        Joint name.
    lower_rad, upper_rad : float
        Limits (rad); ``-inf`` / ``inf`` for none.
    stiffness_nm_per_rad : float
        Spring acting on the violation (N m / rad).
    damping_nms_per_rad : float
        Damper acting while the limit is violated (N m s / rad).
    """

    joint: str
    lower_rad: float
    upper_rad: float
    stiffness_nm_per_rad: float
    damping_nms_per_rad: float


@dataclass(frozen=True)
class ContactPoint:
    """A point of a foot that can touch the ground.

    Attributes
    ----------
    name : str
        Also the name of a Pinocchio frame at the point.
    foot : str
        ``"left"`` or ``"right"``; ``"body"`` for a point that is not on a foot.
    joint_id : int
        Pinocchio joint that carries the point.
    frame_id : int
        Pinocchio frame at the point.
    local_position_m : numpy.ndarray
        Shape (3,), position in the joint frame (m).
    """

    name: str
    foot: str
    joint_id: int
    frame_id: int
    local_position_m: np.ndarray


@dataclass(frozen=True, eq=False)
class Robot:
    """A biped: its parameters, Pinocchio model and what the simulator needs beyond it.

    Attributes
    ----------
    spec : SpringFlamingoSpec or M2Spec
        The parameters it was built from.
    model : pinocchio.Model
        The kinematic tree with inertias; gravity is (0, 0, -9.81) m/s^2.
    planar : bool
        True for x-z plane robots (base: prismatic x, prismatic z, revolute y).
    actuated_joints : tuple of str
        Names of the torque-driven joints, in the order of a torque command.
    actuated_v_index : numpy.ndarray
        Shape (n_act,), index in v of each actuated joint.
    torque_limit_nm : numpy.ndarray
        Shape (n_act,), symmetric actuator torque limits (N m).
    contact_points : tuple of ContactPoint
        Points of the feet that touch the ground.
    soft_stops : tuple of SoftStop
        Joint stops.
    body_points : tuple of ContactPoint
        Points of other parts than the feet (knees, trunk) that touch the ground only in a fall;
        the simulator gives them ground contact and reports when one touches. Their ``foot`` is
        ``"body"``.
    """

    spec: RobotSpec
    model: pin.Model
    planar: bool
    actuated_joints: tuple[str, ...]
    actuated_v_index: np.ndarray
    torque_limit_nm: np.ndarray
    contact_points: tuple[ContactPoint, ...]
    soft_stops: tuple[SoftStop, ...]
    body_points: tuple[ContactPoint, ...] = ()

    @property
    def name(self) -> str:
        """Robot name, as used on the command line."""
        return self.spec.name

    @property
    def nq(self) -> int:
        """Size of the configuration vector q."""
        return self.model.nq

    @property
    def nv(self) -> int:
        """Size of the velocity vector v."""
        return self.model.nv

    @property
    def total_mass_kg(self) -> float:
        """Sum of all link masses (kg)."""
        return float(sum(inertia.mass for inertia in self.model.inertias))

    @property
    def joint_names(self) -> tuple[str, ...]:
        """All joint names but the universe, in model order."""
        return tuple(self.model.names[1:])

    def joint_q_index(self, name: str) -> int:
        """Index in q of the (one-dof) joint ``name``."""
        return self.model.joints[self._joint_id(name)].idx_q

    def joint_v_index(self, name: str) -> int:
        """Index in v of the joint ``name``."""
        return self.model.joints[self._joint_id(name)].idx_v

    def frame_id(self, name: str) -> int:
        """Pinocchio frame id of ``name``; ``ValueError`` if there is none."""
        if not self.model.existFrame(name):
            raise ValueError(f"robot {self.name!r} has no frame {name!r}")
        return self.model.getFrameId(name)

    def _joint_id(self, name: str) -> int:
        if not self.model.existJointName(name):
            raise ValueError(
                f"robot {self.name!r} has no joint {name!r}; joints: {', '.join(self.joint_names)}"
            )
        return self.model.getJointId(name)

    def contact_points_of(self, foot: str) -> tuple[int, ...]:
        """Indices into :attr:`contact_points` of the points of ``foot`` ("left" or "right")."""
        if foot not in ("left", "right"):
            raise ValueError(f"foot must be 'left' or 'right', got {foot!r}")
        return tuple(i for i, c in enumerate(self.contact_points) if c.foot == foot)

    def neutral_configuration(self) -> np.ndarray:
        """Straight legs, feet flat, soles at z = 0 (the hip at its straight-leg height)."""
        q = pin.neutral(self.model)
        q[1 if self.planar else 2] = self.spec.neutral_base_height_m
        return q
