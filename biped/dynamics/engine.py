"""The declared simulator interface: what the layers above ``dynamics`` may call on a simulator.

A walking loop (:func:`biped.tasks.walking.walk`), a learning task
(:class:`biped.tasks.twrl.WalkingTask`), the Gymnasium env and the ``biped`` command drive a
simulator through :class:`PhysicsEngine` alone, so any engine that implements it (ours is
:class:`~biped.dynamics.simulator.Simulator`) walks the same controllers and learned policies.
``tests/dynamics/test_engine.py`` checks both halves: our simulator implements it, and a walk,
learning trials and Gymnasium episodes run through a wrapper that exposes nothing else.

Frames and units
----------------
World frame: x forward, y to the left, z up, gravity along -z; the ground's height is a function
of x (:class:`~biped.dynamics.terrain.Terrain`). Configurations ``q`` and velocities ``v`` are
Pinocchio's, of ``robot.model``: a planar robot's base is (x, z, pitch) in world axes (m, m,
rad) and its velocities (m/s, rad/s); a free-flyer base is position (m) and quaternion (x, y, z,
w) in ``q``, linear and angular velocity in the BASE frame in ``v`` (m/s, rad/s). Joint angles in
rad, joint torques in N m, forces in N, impulses in N s, time in s.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from biped.dynamics.simulator import ExternalForce, Sensors
from biped.dynamics.terrain import Terrain
from biped.robots.robot import Robot

#: The members of :class:`PhysicsEngine`, for checks that nothing else is used.
ENGINE_MEMBERS = (
    "robot",
    "terrain",
    "dt_s",
    "control_period_s",
    "t_s",
    "q",
    "v",
    "sensors",
    "reset",
    "step",
    "set_terrain",
    "apply_push",
)


@runtime_checkable
class PhysicsEngine(Protocol):
    """A robot on a terrain, advanced one control period at a time under held joint torques.

    Attributes
    ----------
    robot : Robot
        What is simulated; ``q`` and ``v`` are vectors of ``robot.model``.
    terrain : Terrain
        The ground walked on now (world frame, height along z as a function of x).
    dt_s : float
        The physics time step (s).
    control_period_s : float
        How long :meth:`step` holds a torque command (s); a whole number of physics steps.
    sensors : Sensors
        What a controller may read, at the current state (see :class:`Sensors` for shapes and
        frames): ``q``, ``v``; ``point_force_n`` (n_points, 3), the ground reaction force on
        each of ``robot.contact_points`` in WORLD axes (N), computed at the same state as ``q``;
        ``foot_force_n`` (2, 3) their sum per foot (N); ``foot_contact`` (2,); ``touchdowns`` and
        ``liftoffs`` (2,), the events of each foot during the last :meth:`step`;
        ``body_contact`` (1,), how many body points (knees, trunk) touch the ground (a fall).
        The arrays are views that the next :meth:`step` or :meth:`reset` overwrites.
    """

    robot: Robot
    terrain: Terrain
    dt_s: float
    control_period_s: float
    sensors: Sensors

    @property
    def t_s(self) -> float:
        """Simulated time since the last :meth:`reset` (s)."""
        ...

    @property
    def q(self) -> np.ndarray:
        """A copy of the configuration (nq,)."""
        ...

    @property
    def v(self) -> np.ndarray:
        """A copy of the velocity (nv,)."""
        ...

    def reset(
        self, q: np.ndarray, v: np.ndarray | None = None, tau_applied_nm: np.ndarray | None = None
    ) -> Sensors:
        """Start a new run at the state (q, v) (v zero by default) at time 0.

        Contacts of the initial state are no touchdown events; scheduled pushes are dropped;
        ``tau_applied_nm`` (n_act,) sets the actuators' state where they have one (a lag).

        Raises
        ------
        ValueError
            If q or v has the wrong shape or is not finite, or the posture is deeper in the
            ground than the ground model allows.
        """
        ...

    def step(self, tau_nm: np.ndarray, n_steps: int | None = None) -> Sensors:
        """Hold the joint torques ``tau_nm`` (n_act,), N m in ``robot.actuated_joints`` order,
        for one control period (or ``n_steps`` physics steps); return the sensors after it.

        Torques beyond ``robot.torque_limit_nm`` are clipped to it.

        Raises
        ------
        ValueError
            If ``tau_nm`` has the wrong shape or is not finite.
        SimulationDiverged
            If the state leaves the physically meaningful range.
        """
        ...

    def set_terrain(self, terrain: Terrain) -> None:
        """Walk on ``terrain`` from the next :meth:`reset` on."""
        ...

    def apply_push(
        self,
        body: str,
        impulse_ns,
        start_s: float,
        duration_s: float = 0.1,
        point_m=None,
    ) -> ExternalForce:
        """Push ``body``: the impulse ``impulse_ns`` (3,), N s in WORLD axes, as a constant force
        over ``duration_s`` from ``start_s`` (s since the reset), at ``point_m`` (3,) in the
        body's frame (m) or at the body's centre of mass by default."""
        ...
