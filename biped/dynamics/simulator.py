"""The :class:`Simulator`: a robot on a terrain, advanced by semi-implicit Euler.

Per physics step: one call of the fused Numba kernel (:mod:`biped.dynamics.step_kernel`:
actuators, soft stops, ground contact, J^T f, integration) and one ``pin.aba``. Controllers read
:class:`Sensors` and send joint torques with :meth:`Simulator.step`, which holds them for one
control period.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from biped.dynamics.contact import GroundContact
from biped.dynamics.kinematics import TreeArrays
from biped.dynamics.step_kernel import (
    ACTUATE,
    ANCHOR,
    APPLIED,
    CMD,
    DEEP_PENETRATION,
    DEPTH,
    FORCE,
    INTEGRATE,
    NONFINITE_COMMAND,
    OK,
    PASSIVE,
    POINT_COLUMNS,
    POSITION,
    STATUS_MESSAGES,
    TAU_TOTAL,
    KernelLayout,
    actuate_kernel,
    physics_kernel,
)
from biped.dynamics.terrain import Terrain, flat
from biped.robots.robot import Robot

_FOOT_CODES = {"left": 0, "right": 1, "body": 2}

DEFAULT_DT_S = 5e-4
DEFAULT_CONTROL_PERIOD_S = 1e-3


def kernels_compiled() -> bool:
    """True when Numba's on-disk cache holds the physics kernel, so no compile is due.

    The first run of a fresh install compiles the kernels (several seconds) and caches them;
    commands use this to say so instead of sitting silent.
    """
    try:
        return os.path.exists(physics_kernel._cache._cache_file._index_path)
    except AttributeError:  # another Numba's internals: assume the worst, say it may compile
        return False


class SimulationDiverged(RuntimeError):
    """The simulation left the physically meaningful range; carries the time and the state.

    Attributes
    ----------
    t_s : float
        Simulated time at which it was detected (s).
    q, v : numpy.ndarray
        The state then.
    reason : str
        What was detected.
    """

    def __init__(self, reason: str, t_s: float, q: np.ndarray, v: np.ndarray) -> None:
        super().__init__(
            f"simulation diverged at t = {t_s:.6f} s: {reason}; "
            f"q = {np.array2string(q, precision=4)}"
        )
        self.reason = reason
        self.t_s = t_s
        self.q = q.copy()
        self.v = v.copy()


@dataclass(frozen=True)
class Sensors:
    """What a controller may read. Read-only views, valid until the next :meth:`Simulator.step`.

    Attributes
    ----------
    q, v : numpy.ndarray
        Configuration (nq,) and velocity (nv,).
    tau_applied_nm : numpy.ndarray
        Shape (n_act,), actuator torques acting now (after limits and lag).
    point_force_n : numpy.ndarray
        Shape (n_points, 3), ground reaction force on each contact point, world frame (N).
    point_position_m : numpy.ndarray
        Shape (n_points, 3), world positions of the contact points (m).
    foot_force_n : numpy.ndarray
        Shape (2, 3), total ground reaction force on the left (0) and right (1) foot (N).
    foot_contact : numpy.ndarray
        Shape (2,), 1 where a foot touches the ground.
    touchdowns, liftoffs : numpy.ndarray
        Shape (2,), touchdown and lift-off events of each foot during the last step.
    body_contact : numpy.ndarray
        Shape (1,), how many of the robot's body points (knees, trunk) touch the ground: a fall.
    """

    q: np.ndarray
    v: np.ndarray
    tau_applied_nm: np.ndarray
    point_force_n: np.ndarray
    point_position_m: np.ndarray
    foot_force_n: np.ndarray
    foot_contact: np.ndarray
    touchdowns: np.ndarray
    liftoffs: np.ndarray
    body_contact: np.ndarray


def _read_only(a: np.ndarray) -> np.ndarray:
    view = a.view()
    view.flags.writeable = False
    return view


class Simulator:
    """A robot on a terrain under compliant ground contact.

    Parameters
    ----------
    robot : Robot
        What to simulate.
    terrain : Terrain, optional
        Ground profile; flat at z = 0 by default.
    contact : GroundContact, optional
        Ground parameters.
    dt_s : float
        Physics time step (s). The default is justified by ``tests/dynamics/test_convergence.py``.
    control_period_s : float
        Time over which :meth:`step` holds a torque command (s); a whole number of physics steps.
    actuator_lag_s : float
        Time constant of a first-order lag between commanded and applied torque (s); 0 for none.
    gravity : bool
        False removes gravity (for energy checks).
    soft_stops : bool
        False removes the joint soft stops.
    """

    def __init__(
        self,
        robot: Robot,
        terrain: Terrain | None = None,
        contact: GroundContact | None = None,
        dt_s: float = DEFAULT_DT_S,
        control_period_s: float = DEFAULT_CONTROL_PERIOD_S,
        actuator_lag_s: float = 0.0,
        gravity: bool = True,
        soft_stops: bool = True,
    ) -> None:
        if not (isinstance(dt_s, (int, float)) and math.isfinite(dt_s) and dt_s > 0.0):
            raise ValueError(f"dt_s must be a positive finite number, got {dt_s!r}")
        if not (math.isfinite(control_period_s) and control_period_s > 0.0):
            raise ValueError(f"control_period_s must be positive, got {control_period_s!r}")
        ratio = control_period_s / dt_s
        if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
            raise ValueError(
                f"control_period_s = {control_period_s} s is not a whole number of physics steps "
                f"of dt_s = {dt_s} s (ratio {ratio:.6g})"
            )
        if not (math.isfinite(actuator_lag_s) and actuator_lag_s >= 0.0):
            raise ValueError(f"actuator_lag_s must be non-negative, got {actuator_lag_s!r}")
        self.robot = robot
        self.terrain = terrain if terrain is not None else flat()
        self.contact = contact if contact is not None else GroundContact()
        self.dt_s = float(dt_s)
        self.control_period_s = float(control_period_s)
        self.steps_per_control = int(round(ratio))
        self.actuator_lag_s = float(actuator_lag_s)

        model = robot.model.copy()
        if not gravity:
            model.gravity = pin.Motion.Zero()
        self.model = model
        self.data = model.createData()
        tree = TreeArrays.from_model(model)
        stops = robot.soft_stops if soft_stops else ()
        self.layout = KernelLayout(
            nq=model.nq,
            nv=model.nv,
            n_joints=model.njoints,
            n_points=len(robot.contact_points) + len(robot.body_points),
            n_actuators=len(robot.actuated_joints),
            n_stops=len(stops),
            n_knots=self.terrain.x_m.size,
        )
        stop_ids = [model.getJointId(s.joint) for s in stops]
        # Foot points first, so that their indices are those of robot.contact_points.
        points = robot.contact_points + robot.body_points
        n_feet = len(robot.contact_points)
        self._ip = self.layout.pack_ints(
            tree.joints,
            [(c.joint_id, _FOOT_CODES[c.foot]) for c in points],
            robot.actuated_v_index,
            [(model.joints[j].idx_q, model.joints[j].idx_v) for j in stop_ids],
        )
        lag_alpha = 1.0 if actuator_lag_s == 0.0 else -math.expm1(-self.dt_s / actuator_lag_s)
        self._fp = self.layout.pack_floats(
            self.dt_s,
            lag_alpha,
            self.contact.as_array(),
            tree.placements,
            np.array([c.local_position_m for c in points]),
            robot.torque_limit_nm,
            np.array(
                [
                    [s.lower_rad, s.upper_rad, s.stiffness_nm_per_rad, s.damping_nms_per_rad]
                    for s in stops
                ]
            ).reshape(-1, 4),
            self.terrain.knots,
        )
        s = self.layout.state_slices()
        f = self.layout.flag_slices()
        self._x = np.zeros(s["_size"].stop)
        self._flags = np.zeros(f["_size"].stop, dtype=np.int64)
        npt, na, nv = self.layout.n_points, self.layout.n_actuators, model.nv
        self._q = self._x[s["q"]]
        self._v = self._x[s["v"]]
        tau = self._x[s["tau"]].reshape(2, nv)
        actuators = self._x[s["actuators"]].reshape(2, na)
        points = self._x[s["points"]].reshape(npt, POINT_COLUMNS)
        self._tau_total = tau[TAU_TOTAL]
        self._tau_cmd = actuators[CMD]
        self._tau_applied = actuators[APPLIED]
        self._anchors = points[:n_feet, ANCHOR : ANCHOR + 3]
        self._point_depth = points[:n_feet, DEPTH]
        self._ddq = self.data.ddq
        self._step_count = 0
        self.sensors = Sensors(
            q=_read_only(self._q),
            v=_read_only(self._v),
            tau_applied_nm=_read_only(self._tau_applied),
            point_force_n=_read_only(points[:n_feet, FORCE : FORCE + 3]),
            point_position_m=_read_only(points[:n_feet, POSITION : POSITION + 3]),
            foot_force_n=_read_only(self._x[s["foot_force"]].reshape(2, 3)),
            foot_contact=_read_only(self._flags[f["foot_contact"]]),
            touchdowns=_read_only(self._flags[f["touchdowns"]]),
            liftoffs=_read_only(self._flags[f["liftoffs"]]),
            body_contact=_read_only(self._flags[f["body_contact"]]),
        )
        self._events = self._flags[f["touchdowns"].start : f["liftoffs"].stop]
        self._contact_flags = self._flags[f["contact"]][:n_feet]
        # Start at the neutral posture; on uneven terrain that may be in the ground, which is the
        # caller's to fix with reset(), so a deep first penetration is not an error here.
        self._reset_state(robot.neutral_configuration(), np.zeros(model.nv), None)

    # -- state -----------------------------------------------------------------------------------

    @property
    def t_s(self) -> float:
        """Simulated time since the last reset (s)."""
        return self._step_count * self.dt_s

    @property
    def q(self) -> np.ndarray:
        """A copy of the configuration."""
        return self._q.copy()

    @property
    def v(self) -> np.ndarray:
        """A copy of the velocity."""
        return self._v.copy()

    @property
    def anchors_m(self) -> np.ndarray:
        """Touchdown anchors of the contact points (n_points, 3); stale for points in the air."""
        return self._anchors.copy()

    @property
    def point_in_contact(self) -> np.ndarray:
        """1 for each contact point on the ground."""
        return self._contact_flags.copy()

    @property
    def point_depth_m(self) -> np.ndarray:
        """Penetration depth of each contact point (m, negative above the ground)."""
        return self._point_depth.copy()

    def reset(
        self, q: np.ndarray, v: np.ndarray | None = None, tau_applied_nm: np.ndarray | None = None
    ) -> Sensors:
        """Put the robot at (q, v), with fresh contact anchors and time 0."""
        q = np.asarray(q, dtype=float)
        v = np.zeros(self.model.nv) if v is None else np.asarray(v, dtype=float)
        if q.shape != (self.model.nq,) or v.shape != (self.model.nv,):
            raise ValueError(
                f"reset needs q of shape ({self.model.nq},) and v of shape ({self.model.nv},), "
                f"got {q.shape} and {v.shape}"
            )
        if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
            raise ValueError("reset: q and v must be finite (got NaN or inf)")
        if not self.robot.planar:
            norm = np.linalg.norm(q[3:7])
            if abs(norm - 1.0) > 1e-6:
                raise ValueError(f"reset: the base quaternion q[3:7] must be unit, has norm {norm}")
        status = self._reset_state(q, v, tau_applied_nm)
        if status == DEEP_PENETRATION:
            raise ValueError(
                "reset: the posture puts a contact point deeper than max_penetration_m = "
                f"{self.contact.max_penetration_m} m into the ground (depths "
                f"{np.array2string(self._point_depth, precision=4)} m)"
            )
        self._check(status)
        return self.sensors

    def _reset_state(self, q: np.ndarray, v: np.ndarray, tau_applied_nm) -> int:
        self._x[:] = 0.0
        self._flags[:] = 0
        self._q[:] = q
        self._v[:] = v
        if tau_applied_nm is not None:
            self._tau_applied[:] = tau_applied_nm
        self._step_count = 0
        status = physics_kernel(PASSIVE, self._x, self._flags, self._fp, self._ip, self._ddq)
        # The contacts of the initial state are not touchdown events.
        self._events[:] = 0
        return status

    def step(self, tau_nm: np.ndarray, n_steps: int | None = None) -> Sensors:
        """Hold the torque command ``tau_nm`` (n_act,) for one control period (or ``n_steps``)."""
        n = self.steps_per_control if n_steps is None else n_steps
        if (
            type(tau_nm) is not np.ndarray
            or tau_nm.dtype != np.float64
            or tau_nm.shape != self._tau_cmd.shape
        ):
            tau_nm = self._as_command(tau_nm)
        kernel = physics_kernel
        aba = pin.aba
        model, data = self.model, self.data
        x, flags, fp, ip, ddq = self._x, self._flags, self._fp, self._ip, self._ddq
        q, v, tau_total = self._q, self._v, self._tau_total
        status = actuate_kernel(tau_nm, x, flags, fp, ip)
        if status != OK:
            self._check(status)
        aba(model, data, q, v, tau_total)
        full = INTEGRATE | PASSIVE | ACTUATE
        for _ in range(n - 1):
            status = kernel(full, x, flags, fp, ip, ddq)
            if status != OK:
                self._step_count += 1
                self._check(status)
            self._step_count += 1
            aba(model, data, q, v, tau_total)
        status = kernel(INTEGRATE | PASSIVE, x, flags, fp, ip, ddq)
        self._step_count += 1
        if status != OK:
            self._check(status)
        return self.sensors

    def _as_command(self, tau_nm) -> np.ndarray:
        tau = np.asarray(tau_nm, dtype=np.float64)
        if tau.shape != self._tau_cmd.shape:
            raise ValueError(
                f"tau_nm must have shape ({self.layout.n_actuators},) for the joints "
                f"{', '.join(self.robot.actuated_joints)}; got {np.shape(tau_nm)}"
            )
        return np.ascontiguousarray(tau)

    def _check(self, status: int) -> None:
        if status == NONFINITE_COMMAND:
            raise ValueError(f"tau_nm must be finite, got {self._tau_cmd}")
        if status != OK:
            raise SimulationDiverged(STATUS_MESSAGES[status], self.t_s, self._q, self._v)

    # -- energies (for checks; these call Pinocchio from Python) ----------------------------------

    def kinetic_energy_j(self) -> float:
        """Kinetic energy of the robot (J)."""
        return float(pin.computeKineticEnergy(self.model, self.data, self._q, self._v))

    def potential_energy_j(self) -> float:
        """Gravitational potential energy of the robot (J), zero at z = 0."""
        return float(pin.computePotentialEnergy(self.model, self.data, self._q))
