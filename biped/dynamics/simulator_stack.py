"""N single :class:`~biped.dynamics.simulator.Simulator` s behind a batch's interface.

:class:`SimulatorStack` steps N robots one after the other, each on its own
:class:`Simulator`, and offers what a batched closed loop (:mod:`biped.tasks.batch_walk`) asks
of :class:`~biped.dynamics.batch_simulator.BatchSimulator`: per-slot reset (state and
terrain), freeze, one (N, n_act) torque command per control period and stacked sensors. It
costs what N single simulators cost; it is there as the batch's reference (each robot bit for
bit the single simulator's, pushes included) and for what a batch cannot do.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from biped.dynamics.simulator import Sensors, SimulationDiverged, Simulator
from biped.dynamics.terrain import Terrain
from biped.robots.robot import Robot


class StackSensors(NamedTuple):
    """The sensors a batched closed loop reads of every robot, with a leading N axis (copies).

    Attributes
    ----------
    q, v : numpy.ndarray
        (N, nq), (N, nv).
    point_force_n : numpy.ndarray
        (N, n_points, 3) ground force on each contact point (N).
    body_contact : numpy.ndarray
        (N, 1) body points on the ground.
    """

    q: np.ndarray
    v: np.ndarray
    point_force_n: np.ndarray
    body_contact: np.ndarray


class StackDiverged(SimulationDiverged):
    """Robots of a stack diverged: ``slot`` the first, ``slots`` all that did this period
    (each then frozen until its reset); the others completed the period."""

    def __init__(self, slot: int, slots: tuple[int, ...], first: SimulationDiverged) -> None:
        super().__init__(first.reason, first.t_s, first.q, first.v, first.kind)
        self.slot = slot
        self.slots = slots
        self.errors: dict[int, SimulationDiverged] = {}


class SimulatorStack:
    """N robots of one model, each on its own :class:`Simulator` (see the module).

    Parameters
    ----------
    robot : Robot
        What to simulate, N times.
    n_robots : int
        N (>= 1).
    terrain : Terrain or sequence of Terrain, optional
        One ground for all or one per robot (flat by default).
    **options
        The :class:`Simulator` 's other options (``dt_s``, ``control_period_s``, ...).
    """

    def __init__(
        self,
        robot: Robot,
        n_robots: int,
        terrain: Terrain | Sequence[Terrain] | None = None,
        **options,
    ) -> None:
        if isinstance(n_robots, bool) or not isinstance(n_robots, int) or n_robots < 1:
            raise ValueError(f"n_robots must be a positive integer, got {n_robots!r}")
        terrains = (
            [terrain] * n_robots
            if terrain is None or isinstance(terrain, Terrain)
            else list(terrain)
        )
        if len(terrains) != n_robots:
            raise ValueError(f"terrain needs n_robots = {n_robots} Terrains, got {len(terrains)}")
        self.robot = robot
        self.n_robots = n_robots
        self.sims = [Simulator(robot, terrain=t, **options) for t in terrains]
        self.control_period_s = self.sims[0].control_period_s
        self.dt_s = self.sims[0].dt_s
        self._live = np.ones(n_robots, dtype=bool)
        self._diverged = np.zeros(n_robots, dtype=bool)
        n_points = len(robot.contact_points)
        self.batch_sensors = StackSensors(
            np.zeros((n_robots, robot.nq)),
            np.zeros((n_robots, robot.nv)),
            np.zeros((n_robots, n_points, 3)),
            np.zeros((n_robots, 1), dtype=np.int64),
        )
        for r in range(n_robots):
            self._gather(r)

    @property
    def active(self) -> np.ndarray:
        """(N,) True for the robots :meth:`step` advances."""
        return self._live.copy()

    def sensors(self, slot: int) -> Sensors:
        """Robot ``slot``'s own simulator's sensors."""
        return self.sims[slot].sensors

    def terrain(self, slot: int) -> Terrain:
        """The ground robot ``slot`` walks on."""
        return self.sims[slot].terrain

    def reset(
        self, slot: int, q: np.ndarray, v: np.ndarray | None = None, terrain: Terrain | None = None
    ) -> Sensors:
        """Put robot ``slot`` at (q, v), on ``terrain`` if given; the others are not touched."""
        sim = self.sims[slot]
        if terrain is not None and terrain is not sim.terrain:
            sim.set_terrain(terrain)
        sensors = sim.reset(q, v)
        self._live[slot] = True
        self._diverged[slot] = False
        self._gather(slot)
        return sensors

    def apply_push(
        self, slot: int, body: str, impulse_ns, start_s: float, duration_s: float = 0.1
    ) -> None:
        """:meth:`Simulator.apply_push` on robot ``slot`` (after its reset)."""
        self.sims[slot].apply_push(body, impulse_ns, start_s, duration_s)

    def freeze(self, slot: int) -> None:
        """Stop advancing robot ``slot`` until its next :meth:`reset` (or :meth:`resume`)."""
        self._live[slot] = False

    def pause(self, slot: int) -> None:
        """:meth:`freeze`, to be undone by :meth:`resume`."""
        self.freeze(slot)

    def resume(self, slot: int) -> None:
        """Advance robot ``slot`` again from where it was paused (its own simulator was not
        touched meanwhile).

        Raises
        ------
        ValueError
            If the slot diverged: only :meth:`reset` revives it.
        """
        if self._diverged[slot]:
            raise ValueError(f"slot {slot} diverged; only reset() can start it again")
        self._live[slot] = True

    def step(self, tau_nm: np.ndarray) -> StackSensors:
        """Hold ``tau_nm[r]`` on each active robot r for one control period.

        Raises
        ------
        StackDiverged
            After the others' period, for the robots whose simulation diverged (frozen).
        """
        errors: dict[int, SimulationDiverged] = {}
        for r in np.flatnonzero(self._live).tolist():
            try:
                self.sims[r].step(tau_nm[r])
            except SimulationDiverged as exc:
                errors[r] = exc
                self._live[r] = False
                self._diverged[r] = True
            self._gather(r)
        if errors:
            slots = tuple(errors)
            exc = StackDiverged(slots[0], slots, errors[slots[0]])
            exc.errors = errors
            raise exc
        return self.batch_sensors

    def _gather(self, r: int) -> None:
        s = self.sims[r].sensors
        b = self.batch_sensors
        b.q[r] = s.q
        b.v[r] = s.v
        b.point_force_n[r] = s.point_force_n
        b.body_contact[r] = s.body_contact


__all__ = ["SimulatorStack", "StackDiverged", "StackSensors"]
