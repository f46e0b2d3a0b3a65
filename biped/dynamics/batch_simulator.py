"""The :class:`BatchSimulator`: N robots of one model, each on its own terrain, stepped together.

Robot r's arrays are row r of five 2-D arrays laid out as the single robot's, and the single
robot's fused kernel runs on each row (:mod:`biped.dynamics.batch_kernel`). The accelerations
come from the Numba ABA (:mod:`biped.dynamics.aba_kernel`; ``aba="numba"``, the default: a whole
control period of all N robots is one Numba call) or from ``pin.abaInParallel`` (``aba=
"pinocchio"``: one Pinocchio call and one kernel call per physics step). The Python of a step,
and the unboxing of a kernel's arguments, is paid once per batch instead of once per robot.

Each robot's arithmetic is that of a :class:`~biped.dynamics.simulator.Simulator` on the same
robot but for the ABA: the Numba one sums in another order, ``abaInParallel`` runs Pinocchio's
WORLD convention where ``pin.aba`` from Python defaults to LOCAL; both agree with it to
round-off, so a robot of a batch follows the single simulator's trajectory to round-off
amplified by the contact events, not bit for bit. A robot's own trajectory is bit for bit the
same whatever N, whatever slot it sits in and whatever the other robots do: every robot has its
own rows of every array, and no kernel mixes rows.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numba
import numpy as np
import pinocchio as pin

from biped.dynamics.aba_kernel import tree_constants, tree_scratch_size
from biped.dynamics.batch_kernel import (
    MAX_SCHEDULED,
    direct_batch_kernels,
    direct_period_kernel,
    row_physics,
)
from biped.dynamics.contact import GroundContact
from biped.dynamics.kinematics import TreeArrays
from biped.dynamics.simulator import (
    DEFAULT_CONTROL_PERIOD_S,
    DEFAULT_DT_S,
    ExternalForce,
    Sensors,
    SimulationDiverged,
    Simulator,
    checked_state,
    divergence_reason,
    push_force_n,
)
from biped.dynamics.step_kernel import (
    ACTUATE,
    ANCHOR,
    APPLIED,
    DEEP_PENETRATION,
    DEPTH,
    EXTERNAL,
    EXTERNAL_COLUMNS,
    FORCE,
    INTEGRATE,
    OK,
    PASSIVE,
    POINT_COLUMNS,
    POSITION,
)
from biped.dynamics.terrain import Terrain, flat
from biped.robots.robot import Robot
from biped.validation import check_whole_number

#: The most robots in one batch (a million robots is a typo).
MAX_ROBOTS = 100_000
#: Where the batch's accelerations come from (see :class:`BatchSimulator`).
ABA_ENGINES = ("numba", "pinocchio")

_HELD = INTEGRATE | PASSIVE | ACTUATE
_LAST = INTEGRATE | PASSIVE
_FLOAT64 = np.dtype(np.float64)


class BatchSimulationDiverged(SimulationDiverged):
    """A robot of a batch diverged; ``slot`` says which (``slots`` all that did this period).

    The other robots completed the control period normally; the diverged ones are frozen (no
    longer stepped) until their slot is reset.

    Attributes
    ----------
    slot : int
        The first diverged slot.
    slots : tuple of int
        Every slot that diverged during the control period.
    """

    def __init__(
        self, slot: int, slots: tuple[int, ...], reason: str, t_s: float, q, v, kind: str
    ) -> None:
        super().__init__(f"slot {slot}: {reason}", t_s, q, v, kind)
        self.slot = slot
        self.slots = slots


@dataclass(frozen=True)
class BatchSensors:
    """The :class:`~biped.dynamics.simulator.Sensors` of every robot, with a leading N axis.

    Read-only views into the batch's state (strided: row r is robot r), valid until the next
    :meth:`BatchSimulator.step`. Row r of each field is field of ``sensors(r)``.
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


def _sensor_views(x: np.ndarray, flags: np.ndarray, layout, n_feet: int) -> dict:
    """The fields of :class:`Sensors` as read-only views of a state row (1-D ``x``, ``flags``)
    or of all rows (2-D, each field then gets a leading axis)."""
    s = layout.state_slices()
    f = layout.flag_slices()
    lead = x.shape[:-1]
    points = x[..., s["points"]].reshape(*lead, layout.n_points, POINT_COLUMNS)
    actuators = x[..., s["actuators"]].reshape(*lead, 2, layout.n_actuators)
    views = {
        "q": x[..., s["q"]],
        "v": x[..., s["v"]],
        "tau_applied_nm": actuators[..., APPLIED, :],
        "point_force_n": points[..., :n_feet, FORCE : FORCE + 3],
        "point_position_m": points[..., :n_feet, POSITION : POSITION + 3],
        "foot_force_n": x[..., s["foot_force"]].reshape(*lead, 2, 3),
        "foot_contact": flags[..., f["foot_contact"]],
        "touchdowns": flags[..., f["touchdowns"]],
        "liftoffs": flags[..., f["liftoffs"]],
        "body_contact": flags[..., f["body_contact"]],
    }
    for name, view in views.items():
        if not np.shares_memory(view, flags if name in _FLAG_FIELDS else x):
            raise AssertionError(f"{name} is not a view")  # a reshape copied: a layout bug
    return {name: _read_only(view) for name, view in views.items()}


_FLAG_FIELDS = ("foot_contact", "touchdowns", "liftoffs", "body_contact")


class BatchSimulator:
    """N robots of one model, each with its own state, terrain and contact anchors.

    All robots step together: :meth:`step` takes an (N, n_act) torque command and holds it for
    one control period. A robot that falls or finishes is put back with :meth:`reset` (its slot
    alone; the others are not disturbed). A robot that diverges raises
    :class:`BatchSimulationDiverged` naming its slot after the others have completed the period,
    and stays frozen until its slot is reset.

    Parameters
    ----------
    robot : Robot
        What to simulate, N times.
    n_robots : int
        N, in [1, :data:`MAX_ROBOTS`].
    terrain : Terrain or sequence of Terrain, optional
        One ground for all, or one per robot; flat at z = 0 by default.
    contact, dt_s, control_period_s, actuator_lag_s, gravity, soft_stops
        As for :class:`~biped.dynamics.simulator.Simulator`, the same for every robot.
    aba : str
        ``"numba"`` (the default, faster: measured in ``docs/simulation.md``) or
        ``"pinocchio"`` (``pin.abaInParallel``).
    threads : int
        Threads that share the robots: Numba's (``prange`` over the robots) for ``"numba"``,
        ``pin.abaInParallel``'s for ``"pinocchio"``; in [1, ``numba.config.NUMBA_NUM_THREADS``].
        Each robot's trajectory is the same bit for bit whatever the number; 2 threads pay on an
        idle 2-core machine, and cost more than they save on a loaded one (the threads wait for
        each other).

    Attributes
    ----------
    n_robots : int
    robot, contact, dt_s, control_period_s, steps_per_control, model
        As for the single simulator.
    layout : KernelLayout
        The layout of each robot's row of the state (the single simulator's, for the first
        robot's terrain; rows differ only in their terrain knots).
    """

    def __init__(
        self,
        robot: Robot,
        n_robots: int,
        terrain: Terrain | Sequence[Terrain] | None = None,
        contact: GroundContact | None = None,
        dt_s: float = DEFAULT_DT_S,
        control_period_s: float = DEFAULT_CONTROL_PERIOD_S,
        actuator_lag_s: float = 0.0,
        gravity: bool = True,
        soft_stops: bool = True,
        aba: str = "numba",
        threads: int = 1,
    ) -> None:
        check_whole_number(n_robots, "n_robots", 1, MAX_ROBOTS)
        most = numba.config.NUMBA_NUM_THREADS
        check_whole_number(threads, "threads", 1, most, " (Numba's threads)")
        if aba not in ABA_ENGINES:
            raise ValueError(f"aba must be one of {', '.join(ABA_ENGINES)}, got {aba!r}")
        n = int(n_robots)
        terrains = self._terrains(terrain, n)
        # One single-robot simulator, the template: it validates the options and packs a robot's
        # arrays exactly as the single path does; every row starts as a copy of its.
        template = Simulator(
            robot, terrains[0], contact, dt_s, control_period_s, actuator_lag_s, gravity, soft_stops
        )
        self._template = template
        self.robot = robot
        self.n_robots = n
        self.contact = template.contact
        self.dt_s = template.dt_s
        self.control_period_s = template.control_period_s
        self.steps_per_control = template.steps_per_control
        self.actuator_lag_s = template.actuator_lag_s
        self.model = template.model
        self.layout = template.layout
        self.aba = aba
        self.threads = int(threads)
        nq, nv = self.model.nq, self.model.nv
        na = self.layout.n_actuators
        self._n_feet = len(robot.contact_points)
        self._terrains = list(terrains)

        self._x = np.zeros((n, template._x.size))
        self._flags = np.zeros((n, template._flags.size), dtype=np.int64)
        self._ip = np.zeros((n, template._ip.size), dtype=np.int64)
        width = max(self._fp_size(t) for t in terrains)
        self._fp = np.zeros((n, width))
        for r, t in enumerate(terrains):
            self._pack_terrain(r, t)
        self._ddq = np.zeros((n, nv))
        self._q_aba = np.zeros((n, nq))
        self._v_aba = np.zeros((n, nv))
        self._tau_aba = np.zeros((n, nv))
        self._live = np.ones(n, dtype=np.int64)
        self._status = np.zeros(n, dtype=np.int64)
        self._steps = np.zeros(n, dtype=np.int64)
        # Scheduled external forces, row r robot r's: (joint, start step, end step) and
        # (force, point in the joint's frame), the first ext_count[r] in the order scheduled.
        self._ext_ints = np.zeros((n, 3 * MAX_SCHEDULED), dtype=np.int64)
        self._ext_floats = np.zeros((n, EXTERNAL_COLUMNS * MAX_SCHEDULED))
        self._ext_count = np.zeros(n, dtype=np.int64)
        self._external: list[list[ExternalForce]] = [[] for _ in range(n)]
        self._ext_args = (self._ext_ints, self._ext_floats, self._ext_count)
        self._command_shape = (n, na)
        # Only the kernels this engine calls (each is a compile of a minute or more on a fresh
        # install, before Numba's cache holds it).
        if aba == "numba":
            self._period = direct_period_kernel(parallel=self.threads > 1)
        else:
            self._period = None
            self._physics, self._actuate = direct_batch_kernels()
            # (nq, N) column-major views of the C-ordered (N, nq) buffers: what abaInParallel
            # reads and writes without a copy.
            self._aba_args = (
                pin.abaInParallel, self.threads, pin.ModelPool(self.model, self.threads),
                self._q_aba.T, self._v_aba.T, self._tau_aba.T, self._ddq.T,
            )  # fmt: skip
        tree = TreeArrays.from_model(self.model)
        self._tree_args = (
            np.ascontiguousarray(tree.joints.ravel()),
            np.ascontiguousarray(tree.placements.ravel()),
            tree_constants(self.model),
            np.zeros((self.threads, tree_scratch_size(self.model.njoints))),
        )
        self._kernel_arrays = (self._x, self._flags, self._fp, self._ip)
        self._exports = (self._q_aba, self._v_aba, self._tau_aba, self._live, self._status)
        s = self.layout.state_slices()
        f = self.layout.flag_slices()
        self._slot_forces = self._x[:, s["external"]]
        self._slot_joints = self._flags[:, f["external_joint"]]
        self._all_depths = self._x[:, s["points"]].reshape(n, -1, POINT_COLUMNS)[:, :, DEPTH]
        self._anchors = self._x[:, s["points"]].reshape(n, -1, POINT_COLUMNS)[
            :, : self._n_feet, ANCHOR : ANCHOR + 3
        ]
        actuators = self._x[:, s["actuators"]].reshape(n, 2, na)
        self._tau_applied = actuators[:, APPLIED, :]
        self._events = self._flags[:, f["touchdowns"].start : f["liftoffs"].stop]
        self._contact_flags = self._flags[:, f["contact"]][:, : self._n_feet]
        self.batch_sensors = BatchSensors(
            **_sensor_views(self._x, self._flags, self.layout, self._n_feet)
        )
        self._sensors = [
            Sensors(**_sensor_views(self._x[r], self._flags[r], self.layout, self._n_feet))
            for r in range(n)
        ]
        neutral = robot.neutral_configuration()
        for r in range(n):
            # The neutral posture; on uneven terrain that may be in the ground, which is the
            # caller's to fix with reset(), as for the single simulator.
            self._reset_row(r, neutral, np.zeros(nv), None)

    # -- construction helpers ---------------------------------------------------------------------

    @staticmethod
    def _terrains(terrain, n: int) -> list[Terrain]:
        if terrain is None or isinstance(terrain, Terrain):
            return [terrain if terrain is not None else flat()] * n
        terrains = list(terrain)
        if len(terrains) != n or not all(isinstance(t, Terrain) for t in terrains):
            raise ValueError(
                f"terrain must be a Terrain or a sequence of n_robots = {n} Terrains, got "
                f"{len(terrains)} items of types {sorted({type(t).__name__ for t in terrains})}"
            )
        return terrains

    def _fp_size(self, terrain: Terrain) -> int:
        return self._template._fp.size - self._template.terrain.knots.size + terrain.knots.size

    def _pack_terrain(self, r: int, terrain: Terrain) -> None:
        """Row r's parameters for ``terrain``, exactly as the single simulator packs them."""
        layout = dataclasses.replace(self._template.layout, n_knots=terrain.x_m.size)
        fp = layout.pack_floats(*self._template._float_parts, terrain.knots)
        if fp.size > self._fp.shape[1]:  # more knots than any row had: widen every row
            wider = np.zeros((self.n_robots, fp.size))
            wider[:, : self._fp.shape[1]] = self._fp
            self._fp = wider
        self._fp[r, :] = 0.0
        self._fp[r, : fp.size] = fp
        self._ip[r] = layout.pack_ints(*self._template._int_parts)
        self._terrains[r] = terrain
        self._kernel_arrays = (self._x, self._flags, self._fp, self._ip)

    # -- state ------------------------------------------------------------------------------------

    def sensors(self, slot: int) -> Sensors:
        """Robot ``slot``'s :class:`Sensors` (views, valid until the next :meth:`step`)."""
        return self._sensors[self._slot(slot)]

    def terrain(self, slot: int) -> Terrain:
        """The ground robot ``slot`` walks on."""
        return self._terrains[self._slot(slot)]

    def t_s(self, slot: int) -> float:
        """Simulated time of robot ``slot`` since its last reset (s)."""
        return int(self._steps[self._slot(slot)]) * self.dt_s

    @property
    def times_s(self) -> np.ndarray:
        """Shape (N,), each robot's time since its last reset (s)."""
        return self._steps * self.dt_s

    @property
    def q(self) -> np.ndarray:
        """A copy of every configuration, (N, nq)."""
        return self.batch_sensors.q.copy()

    @property
    def v(self) -> np.ndarray:
        """A copy of every velocity, (N, nv)."""
        return self.batch_sensors.v.copy()

    @property
    def accelerations(self) -> np.ndarray:
        """A copy of the accelerations (N, nv) of the last physics step: ``pin.abaInParallel``
        at the state and generalized forces that step integrated from."""
        return self._ddq.copy()

    @property
    def active(self) -> np.ndarray:
        """Shape (N,), True for the robots that :meth:`step` advances (not frozen)."""
        return self._live.astype(bool)

    @property
    def anchors_m(self) -> np.ndarray:
        """Touchdown anchors of the contact points, (N, n_points, 3); stale in the air."""
        return self._anchors.copy()

    @property
    def point_in_contact(self) -> np.ndarray:
        """(N, n_points), 1 for each contact point on the ground."""
        return self._contact_flags.copy()

    def freeze(self, slot: int) -> None:
        """Stop advancing robot ``slot`` (a finished episode) until its next :meth:`reset`
        (or :meth:`resume`).

        A frozen robot's state and time stay as they are, bit for bit (the kernels skip its
        rows); its torque command is ignored.
        """
        self._live[self._slot(slot)] = 0

    def pause(self, slot: int) -> None:
        """Stop advancing robot ``slot`` for now (it waits for the others): :meth:`freeze`,
        to be undone by :meth:`resume`."""
        self.freeze(slot)

    def resume(self, slot: int) -> None:
        """Advance robot ``slot`` again from the state where it was paused, as if it had never
        stopped: its next :meth:`step` is the one it would have taken (its time, its scheduled
        pushes counted in its own steps, its actuators' and contacts' state all as they were).

        Raises
        ------
        ValueError
            If the slot diverged (or its reset was refused): only :meth:`reset` revives it.
        """
        r = self._slot(slot)
        if self._status[r] != OK:
            raise ValueError(
                f"slot {r} diverged (or its reset was refused); only reset() can start it again"
            )
        self._live[r] = 1

    def _slot(self, slot) -> int:
        return check_whole_number(slot, "slot", 0, self.n_robots - 1)

    # -- reset and step ---------------------------------------------------------------------------

    def reset(
        self,
        slot: int,
        q: np.ndarray,
        v: np.ndarray | None = None,
        tau_applied_nm: np.ndarray | None = None,
        *,
        terrain: Terrain | None = None,
    ) -> Sensors:
        """Put robot ``slot`` at (q, v), on ``terrain`` if given (else its current one), with
        fresh contact anchors and time 0; it is stepped again from the next :meth:`step`.

        The other robots are not touched.

        Raises
        ------
        ValueError
            If ``slot`` is not in [0, N), q or v have the wrong shape or are not finite, the
            quaternion is not unit, ``terrain`` is not a Terrain, or the posture puts a contact
            point deeper than ``max_penetration_m`` into the ground.
        """
        r = self._slot(slot)
        q, v = checked_state(self.robot, q, v, what=f"reset of slot {r}")
        if terrain is not None:
            if not isinstance(terrain, Terrain):
                raise ValueError(f"terrain must be a Terrain, got {type(terrain).__name__}")
            self._pack_terrain(r, terrain)
        if tau_applied_nm is not None:
            tau_applied_nm = np.asarray(tau_applied_nm, dtype=float)
            if tau_applied_nm.shape != (self.layout.n_actuators,) or not np.all(
                np.isfinite(tau_applied_nm)
            ):
                raise ValueError(
                    f"tau_applied_nm must be {self.layout.n_actuators} finite torques (N m), "
                    f"got {tau_applied_nm!r}"
                )
        status = self._reset_row(r, q, v, tau_applied_nm)
        if status == DEEP_PENETRATION:
            self._live[r] = 0
            self._status[r] = -status
            raise ValueError(
                f"reset of slot {r}: the posture puts a contact point deeper than "
                f"max_penetration_m = {self.contact.max_penetration_m} m into the ground (depths "
                f"{np.array2string(self._all_depths[r, : self._n_feet], precision=4)} m)"
            )
        if status != OK:
            self._live[r] = 0
            self._status[r] = -status
            self._raise(r, (r,), status)
        return self._sensors[r]

    def _reset_row(self, r: int, q: np.ndarray, v: np.ndarray, tau_applied_nm) -> int:
        self._x[r] = 0.0
        self._flags[r] = 0
        self._x[r, : q.size] = q
        self._x[r, q.size : q.size + v.size] = v
        if tau_applied_nm is not None:
            self._tau_applied[r] = tau_applied_nm
        self._steps[r] = 0
        self._status[r] = OK
        self._live[r] = 1
        self._external[r] = []
        self._ext_count[r] = 0
        x, flags, fp, ip = self._kernel_arrays
        status = row_physics(r, PASSIVE, x, flags, fp, ip, self._ddq, *self._exports[:3])
        self._events[r] = 0  # the contacts of the initial state are not touchdown events
        return status

    def step(self, tau_nm: np.ndarray) -> BatchSensors:
        """Hold the torque commands ``tau_nm`` (N, n_act) for one control period.

        Frozen robots (see :attr:`active`) are not advanced and their rows of ``tau_nm`` are
        ignored (they need not be finite).

        Raises
        ------
        ValueError
            If ``tau_nm`` has the wrong shape, or a row of an active robot is not finite.
        BatchSimulationDiverged
            If a robot's state leaves the physically meaningful range; after every other robot
            has completed the period. The diverged robots are frozen.
        """
        if (
            type(tau_nm) is not np.ndarray
            or tau_nm.dtype is not _FLOAT64
            or tau_nm.shape != self._command_shape
            or not tau_nm.flags.c_contiguous
        ):
            tau_nm = self._as_command(tau_nm)
        if not np.isfinite(tau_nm).all():
            bad = np.flatnonzero(~np.isfinite(tau_nm).all(axis=1) & (self._live != 0))
            if bad.size:
                raise ValueError(
                    f"tau_nm must be finite for every active robot; row {int(bad[0])} is "
                    f"{tau_nm[bad[0]]}"
                )
        x, flags, fp, ip = self._kernel_arrays
        if self._period is not None:
            if self.threads > 1:
                numba.set_num_threads(self.threads)
            died = self._period(
                tau_nm, self.steps_per_control, x, flags, fp, ip, self._ddq, self._live,
                self._status, self._steps, *self._ext_args, *self._tree_args,
            )  # fmt: skip
            if died:
                self._raise_new_divergences()
            return self.batch_sensors
        aba, threads, pool, q, v, tau, ddq = self._aba_args
        q_out, v_out, tau_out, live, status = self._exports
        physics, steps, a, ext = self._physics, self._steps, self._ddq, self._ext_args
        died = self._actuate(tau_nm, x, flags, fp, ip, q_out, v_out, tau_out, live, status)
        aba(threads, pool, q, v, tau, ddq)
        held = self.steps_per_control - 1
        while held:
            died += physics(
                _HELD, x, flags, fp, ip, a, q_out, v_out, tau_out, live, status, steps, *ext
            )
            aba(threads, pool, q, v, tau, ddq)
            held -= 1
        died += physics(
            _LAST, x, flags, fp, ip, a, q_out, v_out, tau_out, live, status, steps, *ext
        )
        if died:
            self._raise_new_divergences()
        return self.batch_sensors

    # -- external forces --------------------------------------------------------------------------

    @property
    def body_names(self) -> tuple[str, ...]:
        """Names of the bodies an external force may act on."""
        return self._template.body_names

    def external_forces(self, slot: int) -> tuple[ExternalForce, ...]:
        """Robot ``slot``'s external forces scheduled since its last reset, not ended yet."""
        r = self._slot(slot)
        return tuple(f for f in self._external[r] if f.end_step > self._steps[r])

    def add_external_force(
        self, slot: int, body: str, force_n, start_s: float, duration_s: float, point_m=None
    ) -> ExternalForce:
        """The constant world force ``force_n`` on robot ``slot``'s ``body`` from ``start_s``
        (its time since its reset) for ``duration_s``: as
        :meth:`Simulator.add_external_force <biped.dynamics.simulator.Simulator.add_external_force>`
        (the same checks and the same arithmetic), for one robot. At most
        :data:`~biped.dynamics.batch_kernel.MAX_SCHEDULED` forces a robot may have scheduled and
        not ended."""
        r = self._slot(slot)
        now = int(self._steps[r])
        scheduled = [f for f in self._external[r] if f.end_step > now]
        push = self._template._new_external_force(
            body, force_n, start_s, duration_s, point_m, now, tuple(scheduled)
        )
        if len(scheduled) >= MAX_SCHEDULED:
            raise ValueError(
                f"slot {r} has {len(scheduled)} external forces scheduled; at most "
                f"{MAX_SCHEDULED} may be scheduled at one time"
            )
        scheduled.append(push)
        self._external[r] = scheduled
        for e, f in enumerate(scheduled):
            self._ext_ints[r, 3 * e : 3 * e + 3] = (f.joint_id, f.start_step, f.end_step)
            row = self._ext_floats[r, EXTERNAL_COLUMNS * e : EXTERNAL_COLUMNS * (e + 1)]
            row[:3] = f.force_n
            row[3:] = f.point_in_joint_m
        self._ext_count[r] = len(scheduled)
        if push.start_step == now:
            # The forces of the current state are computed already: add this one to them.
            self._slot_joints[r] = 0
            self._slot_joints[r, 0] = push.joint_id
            self._slot_forces[r, :3] = push.force_n
            self._slot_forces[r, 3:EXTERNAL_COLUMNS] = push.point_in_joint_m
            x, flags, fp, ip = self._kernel_arrays
            status = row_physics(r, EXTERNAL, x, flags, fp, ip, self._ddq, *self._exports[:3])
            if status != OK:
                self._live[r] = 0
                self._status[r] = -status
                self._raise(r, (r,), status)
        return push

    def apply_push(
        self,
        slot: int,
        body: str,
        impulse_ns,
        start_s: float,
        duration_s: float = 0.1,
        point_m=None,
    ) -> ExternalForce:
        """A push on robot ``slot``: the impulse ``impulse_ns`` (3,), N s in world axes, spread
        evenly over ``duration_s`` from ``start_s`` on ``body`` (see
        :meth:`add_external_force`)."""
        force = push_force_n(impulse_ns, duration_s, self.dt_s)
        return self.add_external_force(slot, body, force, start_s, duration_s, point_m)

    def _as_command(self, tau_nm) -> np.ndarray:
        try:
            tau = np.asarray(tau_nm, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"tau_nm must be an array of numbers, got {tau_nm!r}") from None
        if tau.shape != self._command_shape:
            raise ValueError(
                f"tau_nm must have shape {self._command_shape} (n_robots, the joints "
                f"{', '.join(self.robot.actuated_joints)}); got {np.shape(tau_nm)}"
            )
        return np.ascontiguousarray(tau)

    def period_arguments(self) -> tuple | None:
        """What :func:`~biped.dynamics.batch_kernel.batch_period` takes after the command:
        the steps per control period and the batch's arrays, for a compiled caller that runs a
        control period itself (then :meth:`raise_divergences` if it reports a divergence); valid
        until the next :meth:`reset` (a wider terrain widens an array). None unless the batch
        runs that kernel (``aba="numba"`` on one thread)."""
        if self._period is None or self.threads != 1:
            return None
        x, flags, fp, ip = self._kernel_arrays
        return (
            self.steps_per_control, x, flags, fp, ip, self._ddq, self._live, self._status,
            self._steps, *self._ext_args, *self._tree_args,
        )  # fmt: skip

    def raise_divergences(self) -> None:
        """Raise :class:`BatchSimulationDiverged` for the robots a period run by a caller of
        :meth:`period_arguments` reported diverged, as :meth:`step` would have."""
        if np.any(self._status > 0):
            self._raise_new_divergences()

    def _raise_new_divergences(self) -> None:
        """Raise for the slots that diverged since the last check (``status > 0``), marking
        them reported (``status < 0``) so that the next check does not raise for them again."""
        slots = tuple(int(r) for r in np.flatnonzero(self._status > 0))
        status = int(self._status[slots[0]])
        self._status[list(slots)] *= -1
        self._raise(slots[0], slots, status)

    def _raise(self, slot: int, slots: tuple[int, ...], status: int) -> None:
        q = self._x[slot, : self.model.nq]
        v = self._x[slot, self.model.nq : self.model.nq + self.model.nv]
        kind, reason = divergence_reason(
            status, q, v, self.robot.planar, self._all_depths[slot],
            self.contact.max_penetration_m,
        )  # fmt: skip
        raise BatchSimulationDiverged(slot, slots, reason, self.t_s(slot), q, v, kind)
