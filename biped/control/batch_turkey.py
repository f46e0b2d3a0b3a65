"""Turkey Walking for N robots of one model in one Numba call: the batched controller tick.

:class:`BatchTurkeyWalking` holds N slots; each slot is an ordinary controller
(:class:`~biped.control.turkey.TurkeyWalking` for Spring Flamingo,
:class:`~biped.control.turkey3d.TurkeyWalking3D` for M2), with its own parameters, gait state
and foot-placement policy. Attaching a controller to a slot moves its kernel's arrays into row
``slot`` of the batch's stacks (:meth:`TurkeyWalking.move_kernel_arrays`,
:meth:`TurkeyWalking3D.move_kernel_records`), so that the controller itself and the batch read
and write the same memory: its ``reset``, its ``params`` and its ``swing_params`` work as
before, and one call of :func:`planar_batch_tick` or :func:`spatial_batch_tick` ticks every
slot with the single robot's own compiled tick (:func:`~biped.control.turkey_kernel.turkey_tick`,
:func:`~biped.control.turkey3d_kernel.tick`), a thin loop with no copy of its arithmetic.

Python runs only where the single robot's fast tick runs Python: for the slots whose kernel
reported a touchdown (the placement policy's decision, :meth:`TurkeyWalking.after_kernel_touchdown`,
:meth:`TurkeyWalking3D.after_kernel_event`). An M2 slot whose policy needs Python every tick (an
``update`` the kernel does not run) is ticked by its own :meth:`control` instead. A slot's
torques are therefore bit for bit those of the same controller ticked alone.
"""

from __future__ import annotations

import numba
import numpy as np

from biped.bare_views import bare_bytes, bare_floats, bare_ints
from biped.control import turkey3d_kernel, turkey_kernel
from biped.control.terrain_sense import ground_knots
from biped.control.turkey import TurkeyWalking
from biped.control.turkey3d import TurkeyWalking3D
from biped.robots.robot import Robot

#: What a slot's kernel reports when nothing happened (and what an empty slot reports).
NO_EVENT = -1


@numba.njit(cache=True)
def planar_batch_tick(
    t_s: np.ndarray,
    active: np.ndarray,
    q: np.ndarray,
    v: np.ndarray,
    point_force_n: np.ndarray,
    fp: np.ndarray,
    ip: np.ndarray,
    st: np.ndarray,
    ist: np.ndarray,
    tau: np.ndarray,
    out: np.ndarray,
    event: np.ndarray,
    grounds,
) -> int:
    """:func:`~biped.control.turkey_kernel.turkey_tick` of every active slot ``i``, at its own
    time ``t_s[i]`` on its own row of each stack; the landed leg (or -1) into ``event[i]``;
    returns how many slots landed. ``grounds``: each slot's terrain knots as its controller
    knows them ((2, n) arrays in a ``numba.typed.List``,
    :attr:`~biped.control.turkey_core.TurkeyWalkingCore.ground_knots`)."""
    # Rows of bare stacks: no reference counting of each view (a quarter of a step's time).
    fp, ip, st, ist = bare_floats(fp), bare_ints(ip), bare_floats(st), bare_ints(ist)
    tau, out = bare_floats(tau), bare_floats(out)
    events = 0
    for i in range(t_s.shape[0]):
        if active[i]:
            event[i] = turkey_kernel.turkey_tick(
                t_s[i],
                q[i],
                v[i],
                point_force_n[i],
                fp[i],
                ip[i],
                st[i],
                ist[i],
                tau[i],
                out[i],
                grounds[i],
            )
        else:
            event[i] = NO_EVENT
        if event[i] >= 0:
            events += 1
    return events


@numba.njit(cache=True)
def spatial_batch_tick(
    t_s: np.ndarray,
    active: np.ndarray,
    q: np.ndarray,
    v: np.ndarray,
    point_force_n: np.ndarray,
    params_bytes: np.ndarray,
    state_bytes: np.ndarray,
    event: np.ndarray,
    grounds,
) -> int:
    """:func:`~biped.control.turkey3d_kernel.tick` of every active slot ``i`` on row ``i`` of
    the (N, record size) byte stacks; its event (or -1) into ``event[i]``; ``grounds`` as in
    :func:`planar_batch_tick`; returns how many slots had an event."""
    params_bytes, state_bytes = bare_bytes(params_bytes), bare_bytes(state_bytes)
    events = 0
    for i in range(t_s.shape[0]):
        if active[i]:
            event[i] = turkey3d_kernel.tick(
                t_s[i], q[i], v[i], point_force_n[i], params_bytes[i], state_bytes[i], grounds[i]
            )
        else:
            event[i] = NO_EVENT
        if event[i] >= 0:
            events += 1
    return events


class BatchTurkeyWalking:
    """N Turkey Walking controllers of one robot, ticked together (see the module).

    Parameters
    ----------
    robot : Robot
        Spring Flamingo (planar) or M2 (3D); every controller attached must be of this robot's
        shape.
    n_slots : int
        N.

    Attributes
    ----------
    controllers : list of (TurkeyWalking or TurkeyWalking3D or None)
        The controller of each slot (None: empty).
    tau_nm : numpy.ndarray
        (N, n_act) the torques of the last tick (rows of empty slots untouched).
    """

    def __init__(self, robot: Robot, n_slots: int) -> None:
        if isinstance(n_slots, bool) or not isinstance(n_slots, int) or n_slots < 1:
            raise ValueError(f"n_slots must be a positive integer, got {n_slots!r}")
        self.robot = robot
        self.n_slots = n_slots
        self.planar = bool(robot.planar)
        n_act = len(robot.actuated_joints)
        self.controllers: list[TurkeyWalking | TurkeyWalking3D | None] = [None] * n_slots
        self._active = np.zeros(n_slots, dtype=np.uint8)
        self._paused = np.zeros(n_slots, dtype=bool)
        self._one_call = np.zeros(n_slots, dtype=np.uint8)
        self.event = np.full(n_slots, NO_EVENT, dtype=np.int64)
        self._python_slots: list[int] = []
        # Each slot's terrain knots, as its controller knows them (level ground while empty).
        self._no_ground = ground_knots(None)
        self._grounds = numba.typed.List([self._no_ground] * n_slots)
        if self.planar:
            k = turkey_kernel
            self._fp = np.zeros((n_slots, k.N_FLOAT_PARAMS))
            self._ip = np.zeros((n_slots, k.N_INT_PARAMS), dtype=np.int64)
            self._st = np.zeros((n_slots, k.N_FLOAT_STATE))
            self._ist = np.zeros((n_slots, k.N_INT_STATE), dtype=np.int64)
            self.tau_nm = np.zeros((n_slots, n_act))
            self._out = np.zeros((n_slots, k.N_OUT))
        else:
            self._P = np.zeros(n_slots, turkey3d_kernel.PARAMS_DTYPE)
            self._S = np.zeros(n_slots, turkey3d_kernel.STATE_DTYPE)
            self._P_bytes = self._P.view(np.uint8).reshape(n_slots, -1)
            self._S_bytes = self._S.view(np.uint8).reshape(n_slots, -1)
            self.tau_nm = self._S["tau_nm"]

    def attach(self, slot: int, controller: TurkeyWalking | TurkeyWalking3D) -> None:
        """Put ``controller`` in ``slot`` (its kernel state moved into the batch's row; an
        earlier controller of the slot lets go of it)."""
        self._check_slot(slot)
        if not getattr(controller, "fast", False):
            raise ValueError("a batched controller needs fast=True (its kernel's tick)")
        self.detach(slot)
        if self.planar:
            if not isinstance(controller, TurkeyWalking):
                raise ValueError(f"controller must be a TurkeyWalking, got {type(controller)}")
            controller.move_kernel_arrays(
                (
                    self._fp[slot],
                    self._ip[slot],
                    self._st[slot],
                    self._ist[slot],
                    self.tau_nm[slot],
                    self._out[slot],
                )
            )
        else:
            if not isinstance(controller, TurkeyWalking3D):
                raise ValueError(f"controller must be a TurkeyWalking3D, got {type(controller)}")
            controller.move_kernel_records(self._P[slot : slot + 1], self._S[slot : slot + 1])
        self.controllers[slot] = controller
        self._grounds[slot] = controller.ground_knots
        controller.on_ground_change = lambda knots: self._grounds.__setitem__(slot, knots)
        self._paused[slot] = False
        self.refresh(slot)

    def refresh(self, slot: int) -> None:
        """Whether ``slot``'s M2 controller ticks in the batch's call or, its policy needing
        Python every tick, by its own :meth:`control`: read at :meth:`attach`, and again here
        (call it after giving an attached controller another placement policy)."""
        controller = self.controllers[slot]
        ticking = controller is not None and not self._paused[slot]
        self._active[slot] = ticking
        self._one_call[slot] = ticking and (self.planar or controller.ticks_in_one_call)
        self._python_slots = [
            i
            for i, c in enumerate(self.controllers)
            if c is not None and not self._paused[i] and not self._one_call[i]
        ]

    def pause(self, slot: int) -> None:
        """Stop ticking ``slot``'s controller (its robot waits while the others walk on): its
        gait state, decisions and row of :attr:`tau_nm` stay as they are until :meth:`resume`,
        so that it then goes on as if it had never stopped."""
        self._check_slot(slot)
        self._paused[slot] = True
        self.refresh(slot)

    def resume(self, slot: int) -> None:
        """Tick ``slot``'s controller again (see :meth:`pause`)."""
        self._check_slot(slot)
        self._paused[slot] = False
        self.refresh(slot)

    def detach(self, slot: int) -> None:
        """Empty ``slot``; its controller gets its kernel state back in arrays of its own."""
        self._check_slot(slot)
        controller = self.controllers[slot]
        if controller is None:
            return
        if self.planar:
            controller.move_kernel_arrays(tuple(a.copy() for a in controller.kernel_arrays()))
        else:
            controller.move_kernel_records(*(r.copy() for r in controller.kernel_records()))
        controller.on_ground_change = None
        self.controllers[slot] = None
        self._grounds[slot] = self._no_ground
        self._paused[slot] = False
        self.refresh(slot)

    def planar_tick_arguments(self) -> tuple:
        """What :func:`planar_batch_tick` takes after the sensors, up to ``grounds``: for a
        compiled caller that ticks a planar batch itself (then calls
        :meth:`TurkeyWalking.after_kernel_touchdown` for the slots whose :attr:`event` is a
        leg, as :meth:`control` does); preceded by the slots' activity."""
        if not self.planar:
            raise ValueError(f"{self.robot.name} is not planar: its tick is spatial_batch_tick")
        return (
            self._active, self._fp, self._ip, self._st, self._ist, self.tau_nm, self._out,
            self.event, self._grounds,
        )  # fmt: skip

    def control(
        self, t_s: np.ndarray, q: np.ndarray, v: np.ndarray, point_force_n: np.ndarray
    ) -> np.ndarray:
        """One tick of every attached controller: slot ``i`` at time ``t_s[i]`` (s) from its
        sensors ``q[i]`` (nq,), ``v[i]`` (nv,), ``point_force_n[i]`` (n_points, 3); returns
        :attr:`tau_nm` (N, n_act), each row what ``controllers[i].control`` would return."""
        event = self.event
        if self.planar:
            landed = planar_batch_tick(
                t_s, self._active, q, v, point_force_n, self._fp, self._ip, self._st,
                self._ist, self.tau_nm, self._out, event, self._grounds,
            )  # fmt: skip
            if landed:
                for i in np.flatnonzero(event >= 0).tolist():
                    self.controllers[i].after_kernel_touchdown(float(t_s[i]), q[i], v[i])
            return self.tau_nm
        events = spatial_batch_tick(
            t_s, self._one_call, q, v, point_force_n, self._P_bytes, self._S_bytes, event,
            self._grounds,
        )  # fmt: skip
        if events:
            for i in np.flatnonzero(event >= 0).tolist():
                self.controllers[i].after_kernel_event(float(t_s[i]), q[i], v[i], int(event[i]))
        # An M2 slot whose policy needs Python each tick runs its own control, outside.
        for i in self._python_slots:
            self.controllers[i].control(float(t_s[i]), q[i], v[i], point_force_n[i])
        return self.tau_nm

    def _check_slot(self, slot: int) -> None:
        if isinstance(slot, bool) or not isinstance(slot, (int, np.integer)):
            raise ValueError(f"slot must be an integer in [0, {self.n_slots}), got {slot!r}")
        if not 0 <= slot < self.n_slots:
            raise ValueError(f"slot must be in [0, {self.n_slots}), got {slot}")


__all__ = ["NO_EVENT", "BatchTurkeyWalking", "planar_batch_tick", "spatial_batch_tick"]
