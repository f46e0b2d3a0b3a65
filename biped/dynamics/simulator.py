"""The :class:`Simulator`: a robot on a terrain, advanced by semi-implicit Euler.

Per physics step: one call of the fused Numba kernel (:mod:`biped.dynamics.step_kernel`:
actuators, soft stops, ground contact, J^T f, integration) and one ``pin.aba``. Controllers read
:class:`Sensors` and send joint torques with :meth:`Simulator.step`, which holds them for one
control period.

External forces (a push, a tug) are scheduled with :meth:`Simulator.add_external_force` or
:meth:`Simulator.apply_push`: a constant world force on a named body, at its centre of mass or a
given point, over a window of whole physics steps. A control period that no window touches runs
the unchanged fast loop; one that a window touches runs step by step, filling the kernel's
external-force slots before each physics step.
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from biped.dynamics.contact import GroundContact, check_foot_rocking_damping
from biped.dynamics.kinematics import TreeArrays
from biped.dynamics.step_kernel import (
    ACTUATE,
    ANCHOR,
    APPLIED,
    BLOW_UP_SPEED,
    CMD,
    DEEP_PENETRATION,
    DEPTH,
    EXTERNAL,
    EXTERNAL_COLUMNS,
    EXTERNAL_FORCE,
    EXTERNAL_POINT,
    FORCE,
    INTEGRATE,
    MAX_EXTERNAL_FORCES,
    NONFINITE_COMMAND,
    OK,
    PASSIVE,
    POINT_COLUMNS,
    POSITION,
    STATUS_MESSAGES,
    TAU_TOTAL,
    KernelLayout,
    address_table,
    direct_kernels,
    physics_kernel_at,
)
from biped.dynamics.terrain import Terrain, flat
from biped.robots.robot import Robot
from biped.validation import MAX_DURATION_S, check_whole_number, is_number

_FOOT_CODES = {"left": 0, "right": 1, "body": 2}

DEFAULT_DT_S = 5e-4
DEFAULT_CONTROL_PERIOD_S = 1e-3

#: The most physics steps in one control period: a million steps per command is a typo in dt_s.
MAX_STEPS_PER_CONTROL = 1_000_000

#: The kernel modes of a control period's physics steps: all but the last also take the held
#: command through the actuators; the last leaves that to the next period's new command.
_HELD = INTEGRATE | PASSIVE | ACTUATE
_LAST = INTEGRATE | PASSIVE
_FLOAT64 = np.dtype(np.float64)


def kernels_compiled() -> bool:
    """True when Numba's on-disk cache holds the physics kernel, so no compile is due.

    The first run of a fresh install compiles the kernels (several seconds) and caches them;
    commands use this to say so instead of sitting silent.
    """
    try:
        return os.path.exists(physics_kernel_at._cache._cache_file._index_path)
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
    kind : str
        ``"penetration"`` (a contact point went deeper than the ground model allows, at speeds
        a robot may have) or ``"blow-up"`` (the integration diverged: non-finite numbers, or
        speeds above :data:`BLOW_UP_SPEED`, wherever the robot was).
    """

    def __init__(
        self, reason: str, t_s: float, q: np.ndarray, v: np.ndarray, kind: str = "blow-up"
    ) -> None:
        super().__init__(
            f"simulation diverged at t = {t_s:.6f} s: {reason}; "
            f"q = {np.array2string(q, precision=4, max_line_width=1_000_000)}"
        )
        self.reason = reason
        self.kind = kind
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


@dataclass(frozen=True)
class ExternalForce:
    """A constant world force on one body over a window of physics steps.

    It acts on the physics steps ``start_step <= k < end_step``: the step from state k to state
    k + 1 integrates it, so its impulse is ``force_n * (end_step - start_step) * dt``.

    Attributes
    ----------
    body : str
        The body frame's name.
    joint_id : int
        The joint the body moves with.
    force_n : numpy.ndarray
        Shape (3,), the force in world axes (N).
    point_in_joint_m : numpy.ndarray
        Shape (3,), where it acts, in the joint's frame (m).
    start_step, end_step : int
        The window, in physics steps since the last reset.
    dt_s : float
        The physics step (s).
    """

    body: str
    joint_id: int
    force_n: np.ndarray
    point_in_joint_m: np.ndarray
    start_step: int
    end_step: int
    dt_s: float

    @property
    def start_s(self) -> float:
        """When it starts (s since the reset)."""
        return self.start_step * self.dt_s

    @property
    def duration_s(self) -> float:
        """How long it acts (s)."""
        return (self.end_step - self.start_step) * self.dt_s

    @property
    def impulse_ns(self) -> np.ndarray:
        """Shape (3,), the impulse it delivers (N s)."""
        return self.force_n * self.duration_s


def _read_only(a: np.ndarray) -> np.ndarray:
    view = a.view()
    view.flags.writeable = False
    return view



def finite_vector3(name: str, value) -> np.ndarray:
    """``value`` as a (3,) float array, or a ``ValueError`` naming ``name`` if it is not 3 finite
    numbers."""
    try:
        vector = np.array(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        vector = np.full(1, np.nan)  # refused just below, with the same message
    if vector.shape != (3,) or not np.all(np.isfinite(vector)):
        raise ValueError(f"{name} must be 3 finite numbers (world x, y, z), got {value!r}")
    return vector


def push_force_n(impulse_ns, duration_s: float, dt_s: float) -> np.ndarray:
    """The constant world force (N) that delivers the impulse ``impulse_ns`` (3,), N s, over
    ``duration_s`` rounded to whole physics steps of ``dt_s`` (at least one): what a push is,
    in every engine."""
    impulse = finite_vector3("impulse_ns", impulse_ns)
    if not (is_number(duration_s) and duration_s > 0.0):
        raise ValueError(f"duration_s must be a positive time (s), got {duration_s!r}")
    n_steps = max(round(duration_s / dt_s), 1)
    return impulse / (n_steps * dt_s)

class StateReadout:
    """The time and state that both engines report the same way (:class:`Simulator`,
    :class:`~biped.dynamics.mujoco_engine.MujocoSimulator`): from ``_step_count`` steps of
    ``dt_s`` and the arrays ``_q`` and ``_v`` an engine keeps."""

    dt_s: float
    _step_count: int
    _q: np.ndarray
    _v: np.ndarray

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


class Simulator(StateReadout):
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
        if not (is_number(dt_s) and dt_s > 0.0):
            raise ValueError(f"dt_s must be a positive finite number, got {dt_s!r}")
        if not (is_number(control_period_s) and control_period_s > 0.0):
            raise ValueError(f"control_period_s must be positive, got {control_period_s!r}")
        ratio = control_period_s / dt_s
        if not ratio <= MAX_STEPS_PER_CONTROL:
            raise ValueError(
                f"control_period_s / dt_s = {ratio:.6g} physics steps per control period; at most "
                f"{MAX_STEPS_PER_CONTROL} are allowed (dt_s = {dt_s} s is far too small)"
            )
        if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
            raise ValueError(
                f"control_period_s = {control_period_s} s is not a whole number of physics steps "
                f"of dt_s = {dt_s} s (ratio {ratio:.6g})"
            )
        if not (is_number(actuator_lag_s) and actuator_lag_s >= 0.0):
            raise ValueError(f"actuator_lag_s must be non-negative, got {actuator_lag_s!r}")
        self.robot = robot
        self.terrain = terrain if terrain is not None else flat()
        self.contact = contact if contact is not None else GroundContact()
        check_foot_rocking_damping(robot, float(dt_s), self.contact)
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
        self._int_parts = (
            tree.joints,
            [(c.joint_id, _FOOT_CODES[c.foot]) for c in points],
            robot.actuated_v_index,
            [(model.joints[j].idx_q, model.joints[j].idx_v) for j in stop_ids],
        )
        self._ip = self.layout.pack_ints(*self._int_parts)
        lag_alpha = 1.0 if actuator_lag_s == 0.0 else -math.expm1(-self.dt_s / actuator_lag_s)
        self._float_parts = (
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
        )
        self._fp = self.layout.pack_floats(*self._float_parts, self.terrain.knots)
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
        self._command_shape = self._tau_cmd.shape
        self._anchors = points[:n_feet, ANCHOR : ANCHOR + 3]
        self._point_depth = points[:n_feet, DEPTH]
        self._all_depths = points[:, DEPTH]
        self._ddq = self.data.ddq
        self._table = address_table(self._x, self._flags, self._fp, self._ip, self._ddq)
        # What a physics step passes to pin.aba, bound once: attribute loads are a tenth of the
        # Python a step runs.
        self._aba_args = (pin.aba, model, self.data, self._q, self._v, self._tau_total)
        # Called without Numba's type matching: the table's types are fixed, and step() lets
        # through only 1-D float64 commands of the right length.
        self._physics, self._actuate = direct_kernels()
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
        self._external_slots = self._x[s["external"]].reshape(MAX_EXTERNAL_FORCES, EXTERNAL_COLUMNS)
        self._external_joints = self._flags[f["external_joint"]]
        self._external: list[ExternalForce] = []
        self._body_joints = {
            frame.name: frame.parentJoint for frame in model.frames if frame.type == pin.BODY
        }
        # Start at the neutral posture; on uneven terrain that may be in the ground, which is the
        # caller's to fix with reset(), so a deep first penetration is not an error here.
        self._reset_state(robot.neutral_configuration(), np.zeros(model.nv), None)

    # -- state -----------------------------------------------------------------------------------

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

    def set_terrain(self, terrain: Terrain) -> None:
        """Walk on ``terrain`` from the next :meth:`reset` on (a new ground for a new run)."""
        if not isinstance(terrain, Terrain):
            raise ValueError(f"terrain must be a Terrain, got {type(terrain).__name__}")
        self.terrain = terrain
        self.layout = dataclasses.replace(self.layout, n_knots=terrain.x_m.size)
        self._ip = self.layout.pack_ints(*self._int_parts)
        self._fp = self.layout.pack_floats(*self._float_parts, terrain.knots)
        self._table = address_table(self._x, self._flags, self._fp, self._ip, self._ddq)

    @property
    def body_names(self) -> tuple[str, ...]:
        """Names of the bodies an external force may act on."""
        return tuple(self._body_joints)

    @property
    def external_forces(self) -> tuple[ExternalForce, ...]:
        """The external forces scheduled since the last reset that have not ended yet."""
        return tuple(f for f in self._external if f.end_step > self._step_count)

    def reset(
        self, q: np.ndarray, v: np.ndarray | None = None, tau_applied_nm: np.ndarray | None = None
    ) -> Sensors:
        """Put the robot at (q, v), with fresh contact anchors and time 0.

        A reset starts a new run: external forces scheduled before it are dropped.
        """
        q, v = checked_state(self.robot, q, v)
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
        self._external = []
        self._q[:] = q
        self._v[:] = v
        if tau_applied_nm is not None:
            self._tau_applied[:] = tau_applied_nm
        self._step_count = 0
        status = self._physics(PASSIVE, self._table)
        # The contacts of the initial state are not touchdown events.
        self._events[:] = 0
        return status

    def step(self, tau_nm: np.ndarray, n_steps: int | None = None) -> Sensors:
        """Hold the torque command ``tau_nm`` (n_act,) for one control period (or ``n_steps``).

        Raises
        ------
        ValueError
            If ``tau_nm`` has the wrong shape or is not finite, or ``n_steps`` is not a whole
            number in [1, :data:`MAX_STEPS_PER_CONTROL`].
        SimulationDiverged
            If the state leaves the physically meaningful range (see its ``kind``).
        """
        n = self.steps_per_control if n_steps is None else _whole_steps(n_steps)
        if (
            type(tau_nm) is not np.ndarray
            or tau_nm.dtype is not _FLOAT64
            or tau_nm.shape != self._command_shape
        ):
            tau_nm = self._as_command(tau_nm)
        if self._external and self._external_due(n):
            return self._step_with_external(tau_nm, n)
        aba, model, data, q, v, tau_total = self._aba_args
        table, physics = self._table, self._physics
        status = self._actuate(tau_nm, table)
        if status:
            self._check(status)
        aba(model, data, q, v, tau_total)
        held = n - 1  # a while loop: a range costs a fifth of a microsecond to set up
        while held:
            status = physics(_HELD, table)
            if status:
                self._step_count += n - held
                self._check(status)
            aba(model, data, q, v, tau_total)
            held -= 1
        status = physics(_LAST, table)
        self._step_count += n
        if status:
            self._check(status)
        return self.sensors

    # -- external forces --------------------------------------------------------------------------

    def add_external_force(
        self,
        body: str,
        force_n,
        start_s: float,
        duration_s: float,
        point_m=None,
    ) -> ExternalForce:
        """The constant world force ``force_n`` on ``body`` from ``start_s`` for ``duration_s``.

        Parameters
        ----------
        body : str
            A body's name (:attr:`body_names`; the trunk is ``"body"``).
        force_n : array_like
            Shape (3,), the force in world axes (N). A planar robot moves in x-z: its y
            component must be 0.
        start_s : float
            When it starts, in simulated seconds since the last reset (rounded to the nearest
            physics step); not before now.
        duration_s : float
            How long it acts (s): a whole number (>= 1) of physics steps.
        point_m : array_like, optional
            Shape (3,), where it acts, in the body's frame (m); the body's centre of mass by
            default (so a push on the trunk does not also twist it).

        Returns
        -------
        ExternalForce
            What was scheduled. It ends at the next :meth:`reset` at the latest.
        """
        push = self._new_external_force(
            body, force_n, start_s, duration_s, point_m, self._step_count, self.external_forces
        )
        self._external.append(push)
        if push.start_step == self._step_count:
            # The forces of the current state are computed already: add this one to them.
            self._fill_slots([push])
            self._check(self._physics(EXTERNAL, self._table))
        return push

    def _new_external_force(
        self,
        body: str,
        force_n,
        start_s: float,
        duration_s: float,
        point_m,
        now_step: int,
        scheduled: tuple[ExternalForce, ...],
    ) -> ExternalForce:
        """The checked :class:`ExternalForce` of :meth:`add_external_force` at physics step
        ``now_step``, beside the forces ``scheduled`` that have not ended (nothing changes)."""
        joint_id = self._body_joint(body)
        force = self._vector("force_n", force_n)
        if self.robot.planar and force[1] != 0.0:
            raise ValueError(
                f"force_n[1] must be 0: the planar {self.robot.name!r} moves in x-z, got {force[1]}"
            )
        if not (is_number(start_s) and abs(start_s) <= MAX_DURATION_S):
            raise ValueError(
                f"start_s must be a finite time in [0, {MAX_DURATION_S:g}] s, got {start_s!r}"
            )
        start_step = int(round(start_s / self.dt_s))
        if start_step < now_step:
            raise ValueError(
                f"start_s = {start_s} s is before now (t = {now_step * self.dt_s:.6f} s); forces "
                "cannot act in the past"
            )
        if not (is_number(duration_s) and duration_s <= MAX_DURATION_S):
            raise ValueError(
                f"duration_s must be a finite time of at most {MAX_DURATION_S:g} s, "
                f"got {duration_s!r}"
            )
        n_steps = round(duration_s / self.dt_s)
        if n_steps < 1 or abs(duration_s / self.dt_s - n_steps) > 1e-9 * max(n_steps, 1):
            raise ValueError(
                f"duration_s = {duration_s} s must be a whole number (>= 1) of physics steps of "
                f"dt_s = {self.dt_s} s"
            )
        frame = self.model.frames[self.model.getFrameId(body, pin.BODY)]
        if point_m is None:
            point = self.model.inertias[joint_id].lever.copy()
        else:
            point = frame.placement.act(self._vector("point_m", point_m))
        push = ExternalForce(
            body, joint_id, force, np.array(point, dtype=float), start_step,
            start_step + n_steps, self.dt_s,
        )  # fmt: skip
        overlapping = [f for f in scheduled if _overlap(f, push)]
        if len(overlapping) >= MAX_EXTERNAL_FORCES:
            raise ValueError(
                f"at most {MAX_EXTERNAL_FORCES} external forces may act at one time; "
                f"{len(overlapping)} already overlap this one"
            )
        return push

    def apply_push(
        self,
        body: str,
        impulse_ns,
        start_s: float,
        duration_s: float = 0.1,
        point_m=None,
    ) -> ExternalForce:
        """A push: the impulse ``impulse_ns`` (3,), N s in world axes, spread evenly over
        ``duration_s`` from ``start_s`` on ``body`` (see :meth:`add_external_force`)."""
        force = push_force_n(impulse_ns, duration_s, self.dt_s)
        return self.add_external_force(body, force, start_s, duration_s, point_m)

    def _body_joint(self, body: str) -> int:
        if body not in self._body_joints:
            raise ValueError(
                f"body must be one of {', '.join(self._body_joints)} of {self.robot.name!r}, "
                f"got {body!r}"
            )
        return int(self._body_joints[body])

    _vector = staticmethod(finite_vector3)

    def _external_due(self, n: int) -> bool:
        """Whether a force acts on a state the next ``n`` physics steps arrive at (k + 1 to
        k + n); drops the forces that have ended."""
        k = self._step_count
        self._external = [f for f in self._external if f.end_step > k]
        return any(f.start_step <= k + n and f.end_step > k + 1 for f in self._external)

    def _fill_slots(self, forces: list[ExternalForce]) -> int:
        """Put ``forces`` in the kernel's slots (the rest empty); EXTERNAL if there are any."""
        self._external_joints[:] = 0
        for i, f in enumerate(forces):
            self._external_joints[i] = f.joint_id
            self._external_slots[i, EXTERNAL_FORCE : EXTERNAL_FORCE + 3] = f.force_n
            self._external_slots[i, EXTERNAL_POINT : EXTERNAL_POINT + 3] = f.point_in_joint_m
        return EXTERNAL if forces else 0

    def _step_with_external(self, tau_nm: np.ndarray, n: int) -> Sensors:
        """:meth:`step` one physics step at a time, each with the forces acting on it."""
        aba, model, data, q, v, tau_total = self._aba_args
        table = self._table
        status = self._actuate(tau_nm, table)
        if status != OK:
            self._check(status)
        aba(model, data, q, v, tau_total)
        for i in range(n):
            k = self._step_count + 1  # the state this physics step arrives at
            acting = [f for f in self._external if f.start_step <= k < f.end_step]
            mode = (_HELD if i < n - 1 else _LAST) | self._fill_slots(acting)
            status = self._physics(mode, table)
            self._step_count += 1
            if status != OK:
                self._check(status)
            if i < n - 1:
                aba(model, data, q, v, tau_total)
        return self.sensors

    def _as_command(self, tau_nm) -> np.ndarray:
        try:
            tau = np.asarray(tau_nm, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"tau_nm must be an array of numbers, got {tau_nm!r}") from None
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
            kind, reason = self._divergence(status)
            raise SimulationDiverged(reason, self.t_s, self._q, self._v, kind)

    def _divergence(self, status: int) -> tuple[str, str]:
        """The kind and a reason that fits: penetration at sane speeds, or a blow-up."""
        return divergence_reason(
            status, self._q, self._v, self.robot.planar, self._all_depths,
            self.contact.max_penetration_m,
        )  # fmt: skip

    # -- energies and momentum (for checks; these call Pinocchio from Python) ---------------------

    def kinetic_energy_j(self) -> float:
        """Kinetic energy of the robot (J)."""
        return float(pin.computeKineticEnergy(self.model, self.data, self._q, self._v))

    def potential_energy_j(self) -> float:
        """Gravitational potential energy of the robot (J), zero at z = 0."""
        return float(pin.computePotentialEnergy(self.model, self.data, self._q))

    def linear_momentum_ns(self) -> np.ndarray:
        """Total linear momentum of the robot, world axes (N s): m times the CoM velocity."""
        pin.centerOfMass(self.model, self.data, self._q, self._v)
        return self.robot.total_mass_kg * self.data.vcom[0].copy()


def _whole_steps(n_steps) -> int:
    """``n_steps`` as an int, or a ``ValueError`` if it is not a whole number in
    [1, :data:`MAX_STEPS_PER_CONTROL`]."""
    return check_whole_number(n_steps, "n_steps", 1, MAX_STEPS_PER_CONTROL)


def _overlap(a: ExternalForce, b: ExternalForce) -> bool:
    return a.start_step < b.end_step and b.start_step < a.end_step


def checked_state(robot: Robot, q, v, what: str = "reset") -> tuple[np.ndarray, np.ndarray]:
    """``q`` and ``v`` (zeros if None) as float arrays of ``robot``'s sizes, or a ``ValueError``
    (prefixed by ``what``) if they are not numbers of those shapes, not finite, or the free
    flyer's quaternion is not unit."""
    try:
        q = np.asarray(q, dtype=float)
        v = np.zeros(robot.nv) if v is None else np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{what} needs q and v as arrays of numbers, got {q!r}") from None
    if q.shape != (robot.nq,) or v.shape != (robot.nv,):
        raise ValueError(
            f"{what} needs q of shape ({robot.nq},) and v of shape ({robot.nv},), "
            f"got {q.shape} and {v.shape}"
        )
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v))):
        raise ValueError(f"{what}: q and v must be finite (got NaN or inf)")
    if not robot.planar:
        norm = np.linalg.norm(q[3:7])
        if abs(norm - 1.0) > 1e-6:
            raise ValueError(f"{what}: the base quaternion q[3:7] must be unit, has norm {norm}")
    return q, v


def divergence_reason(
    status: int,
    q: np.ndarray,
    v: np.ndarray,
    planar: bool,
    depths_m: np.ndarray,
    max_penetration_m: float,
) -> tuple[str, str]:
    """The kind (``"penetration"`` or ``"blow-up"``) and a reason for a kernel's ``status``.

    A penetration at sane speeds is the ground failing to hold the robot up; anything else is
    the integration blowing up.
    """
    height = float(q[1 if planar else 2])
    speed = float(np.max(np.abs(v))) if v.size else 0.0
    finite = math.isfinite(height) and math.isfinite(speed)
    side = "above" if height >= 0.0 else "below"
    where = f"the base {abs(height):.3g} m {side} z = 0" if finite else "the state not finite"
    if status == DEEP_PENETRATION and finite and speed <= BLOW_UP_SPEED:
        depth = float(np.max(depths_m))
        return "penetration", (
            f"penetration: a contact point went {depth:.3g} m into the ground, deeper than "
            f"max_penetration_m = {max_penetration_m} m (speeds up to "
            f"{speed:.3g} m/s or rad/s, {where}): the ground cannot hold this robot up"
        )
    what = (
        "the state blew up and drove a contact point deeper than max_penetration_m into "
        "the ground"
        if status == DEEP_PENETRATION
        else STATUS_MESSAGES[status]
    )
    size = f"speeds up to {speed:.3g} m/s or rad/s, " if finite else ""
    return "blow-up", (
        f"blow-up: {what} ({size}{where}): the integration is unstable, typically a "
        "robot too light or too stiff for the time step dt_s"
    )
