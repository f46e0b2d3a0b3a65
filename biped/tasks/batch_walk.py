"""Episodes in lockstep: N walks of one task at a time, each tick one batched call per layer.

:class:`BatchEpisodes` walks a stream of episodes of a :class:`~biped.tasks.twrl.WalkingTask`
(each a policy and a generator, as :meth:`~biped.tasks.twrl.WalkingTask.run_episode` takes
them) in N slots: the robots' physics in one batch (a
:class:`~biped.dynamics.batch_simulator.BatchSimulator`, or a
:class:`~biped.dynamics.simulator_stack.SimulatorStack` of single simulators), their Turkey
Walking in one Numba call (:class:`~biped.control.batch_turkey.BatchTurkeyWalking`), the mean
speeds of the failure test in one array operation (:class:`~biped.tasks.failure.BatchMeanSpeed`).
A slot whose episode fails or walks ``success_walk_s`` takes the next episode of the stream.

Each episode is planned by the task itself (:meth:`~biped.tasks.twrl.WalkingTask.plan_episode`:
its conditions, controller and policy) and checked with the single walk's checks in the single
walk's order (divergence, mean speed, lateral mean speed, then every
:data:`~biped.tasks.twrl.CHECK_EVERY_TICKS` the body contact, posture and stall), so its
:class:`~biped.tasks.twrl.Episode` is that of ``run_episode``: bit for bit on a stack of single
simulators, to the batch simulator's round-off on a batch (Pinocchio's parallel ABA agrees with
the single ``pin.aba`` to about 1e-13, which a walk's contacts may amplify).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numba
import numpy as np

from biped.control.batch_turkey import BatchTurkeyWalking, planar_batch_tick
from biped.control.placement import FootPlacementPolicy
from biped.control.turkey3d import TurkeyWalking3D
from biped.dynamics.batch_kernel import batch_period
from biped.dynamics.simulator import SimulationDiverged
from biped.dynamics.simulator_stack import SimulatorStack
from biped.tasks.failure import (
    BatchMeanSpeed,
    Failure,
    planar_periodic_failed,
    ring_mean_update,
)
from biped.tasks.twrl import CHECK_EVERY_TICKS, Episode, Progress, WalkingTask
from biped.tasks.validation import validate

#: The physics of a batch: ``"batch"`` (one BatchSimulator) or ``"stack"`` (single simulators).
PHYSICS = ("batch", "stack")


@dataclass
class EpisodeJob:
    """One episode to walk: a key to report it under, its policy and its generator."""

    key: object
    policy: FootPlacementPolicy
    rng: np.random.Generator


def batch_physics_available() -> bool:
    """Whether :class:`~biped.dynamics.batch_simulator.BatchSimulator` is installed."""
    try:
        from biped.dynamics import batch_simulator  # noqa: F401
    except ImportError:
        return False
    return True


class SlotPushes:
    """What :meth:`~biped.tasks.conditions.Push.apply` calls, for one slot of a batch."""

    def __init__(self, sim, slot: int) -> None:
        self.sim, self.slot = sim, slot

    def apply_push(self, body: str, impulse_ns, start_s: float, duration_s: float) -> None:
        apply = getattr(self.sim, "apply_push", None)
        if apply is None:
            raise ValueError(
                f"physics {type(self.sim).__name__} cannot push a slot; walk pushes with "
                "physics='stack'"
            )
        apply(self.slot, body, impulse_ns, start_s, duration_s)


class BatchEpisodes:
    """N slots walking a task's episodes in lockstep (see the module).

    Parameters
    ----------
    task : WalkingTask
        The task (its robot, parameters, conditions and checks); its engine must be ``"ours"``.
    n_slots : int
        N.
    physics : str
        One of :data:`PHYSICS`.
    """

    def __init__(self, task: WalkingTask, n_slots: int, physics: str = "batch") -> None:
        if isinstance(n_slots, bool) or not isinstance(n_slots, int) or n_slots < 1:
            raise ValueError(f"n_slots must be a positive integer, got {n_slots!r}")
        if physics not in PHYSICS:
            raise ValueError(f"physics must be one of {', '.join(PHYSICS)}, got {physics!r}")
        if task.config.engine != "ours":
            raise ValueError(
                f"a batch walks on engine 'ours', not TWRLConfig.engine = {task.config.engine!r}"
            )
        self.task = task
        self.n_slots = n_slots
        robot, single = task.robot, task.sim
        options = {"dt_s": single.dt_s, "control_period_s": single.control_period_s}
        if physics == "batch":
            from biped.dynamics.batch_simulator import BatchSimulator

            self.sim = BatchSimulator(robot, n_slots, single.terrain, single.contact, **options)
        else:
            self.sim = SimulatorStack(
                robot, n_slots, single.terrain, contact=single.contact, **options
            )
        self.period_s = single.control_period_s
        self.controllers = BatchTurkeyWalking(robot, n_slots)
        config = task.config
        self.mean_speed = BatchMeanSpeed(n_slots, config.speed_averaging_s, self.period_s)
        self.lateral_speed = (
            BatchMeanSpeed(n_slots, config.speed_averaging_s, self.period_s)
            if task.spatial
            else None
        )
        self.n_ticks = int(round(config.success_walk_s / self.period_s))
        # A 3D controller is built once per slot (its sensing is costly), as the task's own is.
        self._controllers_3d = (
            [
                TurkeyWalking3D(robot, task.params, control_period_s=self.period_s)
                for _ in range(n_slots)
            ]
            if task.spatial
            else None
        )
        self._checks = [task.new_check(single.terrain) for _ in range(n_slots)]
        self._jobs: list[EpisodeJob | None] = [None] * n_slots
        self._plans: list = [None] * n_slots
        self._start_xy = np.zeros((n_slots, 2))
        self._changes: list[Iterator[tuple[int, float]]] = [iter(())] * n_slots
        self._change_tick = np.full(n_slots, -1, dtype=np.int64)
        self._change_mps = np.zeros(n_slots)
        self._tick = np.zeros(n_slots, dtype=np.int64)
        self._active = np.zeros(n_slots, dtype=bool)
        self._steps_seen = np.zeros(n_slots, dtype=np.int64)
        self._last_touchdown_s = np.zeros(n_slots)
        self._t_s = np.zeros(n_slots)
        self._code = np.zeros(n_slots, dtype=np.int64)
        self._speed = np.zeros(n_slots)
        self._lateral = np.zeros(n_slots)
        check = self._checks[0]
        lateral = (check.lateral_low_mps, check.lateral_high_mps) if task.spatial else (0.0, 0.0)
        self._window = np.array([check.low_mps, check.high_mps, *lateral])
        self._lateral_ring = (
            self.lateral_speed.ring
            if self.lateral_speed is not None
            else (np.zeros((n_slots, 1)), np.zeros(n_slots, dtype=np.int64))
        )
        planar = not task.spatial
        self._slot_knots = [single.terrain.knots.ravel()] * n_slots
        self._planar = PlanarChecks(
            on=planar,
            event=self.controllers.event,
            stepped=np.zeros(n_slots, dtype=np.int64),
            last_touchdown_s=self._last_touchdown_s,
            body_contact=self.sim.batch_sensors.body_contact,
            knots=np.zeros(0),
            knot_start=np.zeros(n_slots, dtype=np.int64),
            knot_count=np.zeros(n_slots, dtype=np.int64),
            hip_q=np.array(check.hip_q if planar else [0, 0], dtype=np.int64),
            limits=check.periodic_limits if planar else np.zeros(4),
            period_s=self.period_s,
        )
        self._set_knots(0, single.terrain)
        # A planar robot on the batch simulator ticks in one compiled call
        # (planar_lockstep_tick); its arguments are gathered anew after each reset.
        self._fused = planar and physics == "batch" and self.sim.period_arguments() is not None
        self._fused_args: tuple | None = None
        self._fused_entry = None
        nq, nv = robot.model.nq, robot.model.nv
        self._seen = np.zeros((n_slots, nq)), np.zeros((n_slots, nv))
        self._counts = np.zeros(3, dtype=np.int64)

    # -- a slot's episode ----------------------------------------------------------------------

    def _begin(self, slot: int, job: EpisodeJob) -> None:
        """:meth:`WalkingTask.run_episode`'s start of a walk, in ``slot``: the plan, then what
        :meth:`WalkingTask.begin` does to the task's simulator, done to the slot's."""
        task = self.task
        controller_3d = self._controllers_3d[slot] if self._controllers_3d is not None else None
        self.controllers.detach(slot)
        plan = task.plan_episode(job.policy, job.rng, controller_3d=controller_3d)
        conditions, controller = plan.conditions, plan.controller
        start = conditions.start
        check = self._checks[slot]
        check.terrain = conditions.terrain
        sensors = self.sim.reset(slot, start.q, start.v, terrain=conditions.terrain)
        self.mean_speed.reset(slot, float(sensors.q[0]), start.speed_mps)
        if self.lateral_speed is not None:
            self.lateral_speed.reset(slot, float(sensors.q[1]), float(start.v[1]))
        pushes = SlotPushes(self.sim, slot)
        for push in conditions.pushes:
            push.apply(pushes)
        changes = iter(task.speed_changes(conditions))
        self._changes[slot] = changes
        self._change_tick[slot], self._change_mps[slot] = next(changes, (-1, 0.0))
        controller.reset(0.0, first_swing=start.first_swing)
        if task.spatial:
            check.reset_measures()
        self._start_xy[slot] = float(sensors.q[0]), float(sensors.q[1])
        self.controllers.attach(slot, controller)
        self._jobs[slot] = job
        self._plans[slot] = plan
        self._tick[slot] = 0
        self._steps_seen[slot] = 0
        self._last_touchdown_s[slot] = 0.0
        self._planar.stepped[slot] = 0
        self._set_knots(slot, conditions.terrain)
        self._fused_args = None
        self._active[slot] = True

    def _set_knots(self, slot: int, terrain) -> None:
        """Slot ``slot`` walks on ``terrain``: its knots into the planar checks' flat array."""
        self._slot_knots[slot] = terrain.knots.ravel()
        counts = np.array([k.size // 2 for k in self._slot_knots], dtype=np.int64)
        starts = np.concatenate([[0], np.cumsum(2 * counts)[:-1]]).astype(np.int64)
        self._planar.knot_count[:] = counts
        self._planar.knot_start[:] = starts
        self._planar = self._planar._replace(knots=np.concatenate(self._slot_knots))

    def _end(self, slot: int, walk_s: float, failure: Failure | None) -> tuple[object, Episode]:
        """The slot's episode as :meth:`WalkingTask.run_episode` returns it; the slot empties."""
        self._active[slot] = False
        self._ended += 1
        self.sim.freeze(slot)
        plan = self._plans[slot]
        controller = plan.controller
        start_xy_m = tuple(float(x) for x in self._start_xy[slot])
        check = self._checks[slot] if self.task.spatial else None
        touchdowns = controller.touchdowns if plan.conditions.speed_commands else None
        episode = Episode.ended(
            plan.conditions.start, walk_s, failure, controller.steps, start_xy_m,
            self.sim.sensors(slot).q, check, touchdowns,
        )  # fmt: skip
        self.controllers.detach(slot)
        key = self._jobs[slot].key
        self._jobs[slot] = self._plans[slot] = None
        return key, episode

    # -- the lockstep ----------------------------------------------------------------------------

    def run(
        self,
        jobs: Iterable[EpisodeJob],
        on_episode: Callable[[object, Episode], None] | None = None,
    ) -> dict[object, Episode]:
        """Walk every job's episode; return the episodes by key (``on_episode(key, episode)``
        is called as each ends)."""
        pending = iter(jobs)
        done: dict[object, Episode] = {}

        def keep(key: object, episode: Episode) -> None:
            done[key] = episode
            if on_episode is not None:
                on_episode(key, episode)

        self.run_source(lambda: next(pending, None), keep)
        return done

    def run_source(
        self,
        next_job: Callable[[], EpisodeJob | None],
        on_episode: Callable[[object, Episode], None],
    ) -> None:
        """Walk the jobs ``next_job()`` gives whenever a slot is free (None: none now; it is
        asked again when an episode ends), calling ``on_episode(key, episode)`` as each ends;
        return when no episode is walking and ``next_job()`` gives None."""

        def finish(slot: int, walk_s: float, failure: Failure | None) -> None:
            on_episode(*self._end(slot, walk_s, failure))

        self._ended = 1  # (slots to fill: look for them)
        while True:
            if self._ended:
                self._ended = 0
                for slot in np.flatnonzero(~self._active).tolist():
                    job = next_job()
                    if job is None:
                        break
                    self._begin(slot, job)
                if not self._active.any():
                    return
            self._tick_all(finish)

    def _tick_all(self, finish: Callable[[int, float, Failure | None], None]) -> None:
        """One control tick of every active slot (:meth:`WalkingTask._walk`'s body)."""
        if self._fused:
            self._tick_fused(finish)
            return
        period, active, tick, t_s = self.period_s, self._active, self._tick, self._t_s
        if tick_times(active, tick, self._change_tick, period, t_s):
            self._set_speed_commands()
        sensors = self.sim.batch_sensors
        tau = self.controllers.control(t_s, sensors.q, sensors.v, sensors.point_force_n)
        try:
            self.sim.step(tau)
        except SimulationDiverged as exc:
            self._diverged(exc, finish)
        self._after_checks(self._checks_now(), finish)

    def _tick_fused(self, finish: Callable[[int, float, Failure | None], None]) -> None:
        """:meth:`_tick_all` in one compiled call (:func:`planar_lockstep_tick`), Python only
        where the tick needs it: speed commands, the placement policy at touchdowns, the
        episodes that end."""
        args = self._fused_args
        if args is None:
            args = self._fused_args = self._fused_arguments()
        entry = self._fused_entry
        if entry is None:
            # The compiled function itself: no matching of the 60 arguments' types each tick.
            signature = tuple(numba.typeof(a) for a in (False, *args))
            entry = self._fused_entry = planar_lockstep_tick.compile(signature)
        outcome = entry(False, *args)
        if outcome == SPEED_DUE:
            self._set_speed_commands()
            outcome = entry(True, *args)
        if self._counts[0]:
            t_s, controllers, q, v = self._t_s, self.controllers.controllers, *self._seen
            for i in np.flatnonzero(self.controllers.event >= 0).tolist():
                controllers[i].after_kernel_touchdown(float(t_s[i]), q[i], v[i])
        if outcome == BAD_TORQUE:
            # The simulator's step refuses the command with its own ValueError (naming the row).
            self.sim.step(self.controllers.tau_nm)
            self._after_checks(self._checks_now(), finish)
            return
        if outcome == DIVERGED:
            try:
                self.sim.raise_divergences()
            except SimulationDiverged as exc:
                self._diverged(exc, finish)
            self._after_checks(self._checks_now(), finish)
            return
        self._after_checks(int(self._counts[2]), finish)

    def _fused_arguments(self) -> tuple:
        """:func:`planar_lockstep_tick`'s arguments after ``skip_due``."""
        sensors = self.sim.batch_sensors
        active, *controls = self.controllers.planar_tick_arguments()
        return (
            self._active, self._tick, self._change_tick, self.period_s, self._t_s, active,
            sensors.q, sensors.v, sensors.point_force_n, *controls, *self._seen,
            *self.sim.period_arguments(), *self._check_arguments(), self._counts,
        )  # fmt: skip

    def _check_arguments(self) -> tuple:
        """:func:`lockstep_checks`' arguments after ``active, tick, q``."""
        return (
            *self.mean_speed.ring, *self._lateral_ring, self.mean_speed.window_s, self._window,
            self.lateral_speed is not None, CHECK_EVERY_TICKS, self.n_ticks, self._code,
            self._speed, self._lateral, *self._planar,
        )  # fmt: skip

    def _checks_now(self) -> int:
        """:func:`lockstep_checks` of this tick; how many slots have a code."""
        q = self.sim.batch_sensors.q
        return lockstep_checks(self._active, self._tick, q, *self._check_arguments())

    def _set_speed_commands(self) -> None:
        """The speed commands due this tick, each slot's controller told its own."""
        active, tick = self._active, self._tick
        for slot in np.flatnonzero(active & (tick == self._change_tick)).tolist():
            self.controllers.controllers[slot].set_desired_speed(float(self._change_mps[slot]))
            changes = self._changes[slot]
            self._change_tick[slot], self._change_mps[slot] = next(changes, (-1, 0.0))

    def _diverged(self, exc: SimulationDiverged, finish) -> None:
        """The slots of a divergence end their episodes: a fall."""
        errors = getattr(exc, "errors", {})
        for slot in exc.slots:
            reason = errors[slot].reason if slot in errors else slot_reason(exc, slot)
            t = (int(self._tick[slot]) + 1) * self.period_s
            finish(slot, t, Failure("fall", f"simulation diverged: {reason}"))

    def _after_checks(self, events: int, finish) -> None:
        """The episodes the tick's checks (``events`` slots with a code) end."""
        if not events:
            return
        period, tick = self.period_s, self._tick
        code, speed, lateral = self._code, self._speed, self._lateral
        for slot in np.flatnonzero(code).tolist():
            c = int(code[slot])
            if c == SPEED_OUT:
                finish(slot, (int(tick[slot]) + 1) * period, self._checks[slot].speed(speed[slot]))
                continue
            if c == LATERAL_OUT:
                failure = self._checks[slot].lateral_speed(lateral[slot])
                finish(slot, (int(tick[slot]) + 1) * period, failure)
                continue
            if c & CHECK_FAILED:  # the kernel found a failure: the check's own Failure
                t = int(tick[slot]) * period
                failure = self._checks[slot].periodic(
                    self.sim.sensors(slot), t, float(self._last_touchdown_s[slot])
                )
                if failure is not None:
                    finish(slot, t, failure)
                    continue
            if c & CHECK_DUE:
                t = int(tick[slot]) * period  # (the tick already advanced)
                steps = self.controllers.controllers[slot].steps
                if steps != self._steps_seen[slot]:
                    self._steps_seen[slot], self._last_touchdown_s[slot] = steps, t
                failure = self._checks[slot].periodic(
                    self.sim.sensors(slot), t, float(self._last_touchdown_s[slot])
                )
                if failure is not None:
                    finish(slot, t, failure)
                    continue
            if c & WALKED:
                finish(slot, self.n_ticks * period, None)


#: :func:`lockstep_checks`' codes: the mean speed (or the lateral one) out of its window (the
#: tick not advanced); bits of a tick that advanced: the periodic checks are due, the walk is
#: done, the periodic checks (run in the kernel) found a failure.
SPEED_OUT, LATERAL_OUT, CHECK_DUE, WALKED, CHECK_FAILED = 1, 2, 4, 8, 16


@numba.njit(cache=True)
def tick_times(
    active: np.ndarray, tick: np.ndarray, change_tick: np.ndarray, period_s: float, t_s: np.ndarray
) -> int:
    """Each slot's time ``tick * period_s`` into ``t_s``; returns how many active slots have a
    speed command due this tick."""
    due = 0
    for i in range(tick.shape[0]):
        t_s[i] = tick[i] * period_s
        if active[i] and tick[i] == change_tick[i]:
            due += 1
    return due


class PlanarChecks(NamedTuple):
    """What :func:`lockstep_checks` needs to run a planar robot's periodic checks itself
    (passed as separate arguments: Numba types a named tuple argument in about 100 us, a typed
    list in 4 us; hence the knots flat)."""

    on: bool  # run them (a planar robot); else flag CHECK_DUE for Python's checks
    event: np.ndarray  # (N,) the controllers' last events (>= 0: a touchdown)
    stepped: np.ndarray  # (N,) 1 where a touchdown came since the last check
    last_touchdown_s: np.ndarray  # (N,) the walk's time at the check that saw the last step
    body_contact: np.ndarray  # (N, 1) the body points on the ground (the sensors')
    knots: np.ndarray  # every slot's terrain knots, flat: slot r's x then z at knot_start[r]
    knot_start: np.ndarray  # (N,)
    knot_count: np.ndarray  # (N,)
    hip_q: np.ndarray  # the hips' q indices
    limits: np.ndarray  # FailureCheck.periodic_limits
    period_s: float


@numba.njit(cache=True)
def lockstep_checks(
    active: np.ndarray,
    tick: np.ndarray,
    q: np.ndarray,
    ring_x: np.ndarray,
    index_x: np.ndarray,
    ring_y: np.ndarray,
    index_y: np.ndarray,
    window_s: float,
    bounds: np.ndarray,
    lateral: bool,
    check_every: int,
    n_ticks: int,
    code: np.ndarray,
    speed: np.ndarray,
    lateral_speed: np.ndarray,
    planar_on: bool,
    event: np.ndarray,
    stepped: np.ndarray,
    last_touchdown_s: np.ndarray,
    body_contact: np.ndarray,
    knots: np.ndarray,
    knot_start: np.ndarray,
    knot_count: np.ndarray,
    hip_q: np.ndarray,
    limits: np.ndarray,
    period_s: float,
) -> int:
    """After a physics period: each active slot's mean speeds updated
    (:func:`~biped.tasks.failure.ring_mean_update`, the hip's x and, when ``lateral``, its y)
    and tested against ``bounds`` (low, high, lateral low, lateral high; open windows); a slot
    whose speeds pass advances its tick and is flagged when its periodic checks are due (its
    tick before advancing a multiple of ``check_every``) or its walk is done. Returns how many
    slots have a code.

    With ``planar_on`` (a planar robot) the periodic checks run here
    (:func:`~biped.tasks.failure.planar_periodic_failed`, the last touchdown time kept as the
    Python walk keeps it; the arguments after ``planar_on`` are the fields of
    :class:`PlanarChecks`) and a slot is flagged ``CHECK_FAILED`` only where they find a failure,
    instead of ``CHECK_DUE`` whenever they are due."""
    events = 0
    for i in range(tick.shape[0]):
        code[i] = 0
        if not active[i]:
            continue
        v = ring_mean_update(ring_x[i], index_x, i, q[i, 0], window_s)
        speed[i] = v
        if not (bounds[0] < v < bounds[1]):
            code[i] = SPEED_OUT
            events += 1
            continue
        if lateral:
            vy = ring_mean_update(ring_y[i], index_y, i, q[i, 1], window_s)
            lateral_speed[i] = vy
            if not (bounds[2] < vy < bounds[3]):
                code[i] = LATERAL_OUT
                events += 1
                continue
        due = tick[i] % check_every == 0
        tick[i] += 1
        c = 0
        if planar_on:
            if event[i] >= 0:
                stepped[i] = 1
            if due:
                t = tick[i] * period_s
                if stepped[i]:
                    stepped[i] = 0
                    last_touchdown_s[i] = t
                k = knot_start[i]
                n = knot_count[i]
                if planar_periodic_failed(
                    body_contact[i, 0], q[i], knots[k : k + n], knots[k + n : k + 2 * n], hip_q,
                    limits, t, last_touchdown_s[i],
                ):  # fmt: skip
                    c = CHECK_FAILED
        elif due:
            c = CHECK_DUE
        if tick[i] == n_ticks:
            c |= WALKED
        if c:
            code[i] = c
            events += 1
    return events


#: :func:`planar_lockstep_tick`'s outcomes: the tick done; a speed command due (nothing done,
#: Python sets the commands and calls again); a torque not finite (no physics done); a robot
#: diverged (the physics done, the checks not).
TICK_DONE, SPEED_DUE, BAD_TORQUE, DIVERGED = 0, 1, 2, 3


@numba.njit(cache=True)
def planar_lockstep_tick(
    skip_due: bool,
    active: np.ndarray,
    tick: np.ndarray,
    change_tick: np.ndarray,
    period_s: float,
    t_s: np.ndarray,
    control_active: np.ndarray,
    q: np.ndarray,
    v: np.ndarray,
    point_force_n: np.ndarray,
    cfp: np.ndarray,
    cip: np.ndarray,
    cst: np.ndarray,
    cist: np.ndarray,
    tau: np.ndarray,
    out: np.ndarray,
    event: np.ndarray,
    grounds,
    q_seen: np.ndarray,
    v_seen: np.ndarray,
    n_steps: int,
    x: np.ndarray,
    flags: np.ndarray,
    fp: np.ndarray,
    ip: np.ndarray,
    ddq: np.ndarray,
    live: np.ndarray,
    status: np.ndarray,
    steps: np.ndarray,
    ext_ints: np.ndarray,
    ext_floats: np.ndarray,
    ext_count: np.ndarray,
    joints: np.ndarray,
    placements: np.ndarray,
    dyn: np.ndarray,
    scratch: np.ndarray,
    ring_x: np.ndarray,
    index_x: np.ndarray,
    ring_y: np.ndarray,
    index_y: np.ndarray,
    window_s: float,
    bounds: np.ndarray,
    lateral: bool,
    check_every: int,
    n_ticks: int,
    code: np.ndarray,
    speed: np.ndarray,
    lateral_speed: np.ndarray,
    planar_on: bool,
    check_event: np.ndarray,
    stepped: np.ndarray,
    last_touchdown_s: np.ndarray,
    body_contact: np.ndarray,
    knots: np.ndarray,
    knot_start: np.ndarray,
    knot_count: np.ndarray,
    hip_q: np.ndarray,
    limits: np.ndarray,
    check_period_s: float,
    counts: np.ndarray,
) -> int:
    """A whole lockstep tick of planar robots on a batch simulator, in one call: the slots'
    times (:func:`tick_times`), Turkey Walking of every slot
    (:func:`~biped.control.batch_turkey.planar_batch_tick`; the sensors' q and v of the slots
    that landed kept in ``q_seen``, ``v_seen`` for the placement policy, which Python asks
    afterwards: its decision is for the next swing, so it may come after the physics), the
    control period's physics (:func:`~biped.dynamics.batch_kernel.batch_period`) and the
    failure bookkeeping (:func:`lockstep_checks`, its arguments from ``ring_x`` on): the very
    calls, in the order, of the tick Python strings together,
    without the Python between them. ``counts`` gets (landed, died, events). Returns
    :data:`TICK_DONE`, or where it stopped (:data:`SPEED_DUE`, :data:`BAD_TORQUE`,
    :data:`DIVERGED`)."""
    if not skip_due and tick_times(active, tick, change_tick, period_s, t_s):
        return SPEED_DUE
    landed = planar_batch_tick(
        t_s, control_active, q, v, point_force_n, cfp, cip, cst, cist, tau, out, event, grounds
    )
    counts[0] = landed
    if landed:
        for i in range(event.shape[0]):
            if event[i] >= 0:
                q_seen[i] = q[i]
                v_seen[i] = v[i]
    for i in range(tau.shape[0]):
        if live[i]:
            for a in range(tau.shape[1]):
                if not math.isfinite(tau[i, a]):
                    return BAD_TORQUE
    died = batch_period(
        tau, n_steps, x, flags, fp, ip, ddq, live, status, steps, ext_ints, ext_floats,
        ext_count, joints, placements, dyn, scratch,
    )  # fmt: skip
    counts[1] = died
    if died:
        return DIVERGED
    counts[2] = lockstep_checks(
        active, tick, q, ring_x, index_x, ring_y, index_y, window_s, bounds, lateral,
        check_every, n_ticks, code, speed, lateral_speed, planar_on, check_event, stepped,
        last_touchdown_s, body_contact, knots, knot_start, knot_count, hip_q, limits,
        check_period_s,
    )  # fmt: skip
    return TICK_DONE


def learn_lockstep(
    task: WalkingTask,
    progresses: Sequence[Progress],
    n_slots: int | None = None,
    physics: str = "batch",
    on_trial: Callable[[int, Progress], None] | None = None,
) -> list[Progress]:
    """:func:`~biped.tasks.twrl.learn` of several runs (seeds) of one task at once: each run's
    trials one after the other, as alone, its next trial started as its last ends, the runs'
    trials walked in lockstep in ``n_slots`` slots (one per run by default).

    A run's trials are its own: its generator draws its conditions and its learners' choices,
    its learners learn only from its trials, so each run ends as it would on the batch alone
    (N = 1) whatever the other runs do (the batch simulator's determinism). ``on_trial(index,
    progress)`` is called after each trial of run ``index``.
    """
    config = task.config
    runs = list(progresses)
    queue = list(range(len(runs)))  # the runs whose next trial may start
    policies: dict[int, FootPlacementPolicy] = {}

    def next_job() -> EpisodeJob | None:
        while queue:
            index = queue.pop(0)
            progress = runs[index]
            if progress.validation_due(config):
                progress.validation = (progress.trials, validate(task, progress.learners))
            if progress.learned(config) or progress.trials >= config.max_trials:
                continue
            policies[index] = task.trial_policy(progress)
            return EpisodeJob(index, policies[index], progress.rng)
        return None

    def trial_done(index: object, episode: Episode) -> None:
        progress = runs[index]
        task.record_trial(progress, policies.pop(index), episode)
        if on_trial is not None:
            on_trial(index, progress)
        queue.append(index)

    size = n_slots if n_slots is not None else max(1, len(runs))
    BatchEpisodes(task, size, physics).run_source(next_job, trial_done)
    return runs


def slot_reason(exc: SimulationDiverged, slot: int) -> str:
    """The reason of a batch's divergence of ``slot`` (its message names the slot first)."""
    reason = exc.reason
    prefix = f"slot {slot}: "
    return reason[len(prefix) :] if reason.startswith(prefix) else reason


def run_batched(
    task: WalkingTask,
    jobs: Iterable[EpisodeJob],
    n_slots: int,
    physics: str = "batch",
) -> dict[object, Episode]:
    """Walk ``jobs`` on ``task`` in ``n_slots`` slots (fewer if there are fewer jobs)."""
    jobs = list(jobs)
    if not jobs:
        return {}
    return BatchEpisodes(task, min(n_slots, len(jobs)), physics).run(jobs)


__all__ = [
    "PHYSICS",
    "BatchEpisodes",
    "EpisodeJob",
    "SlotPushes",
    "batch_physics_available",
    "learn_lockstep",
    "run_batched",
    "slot_reason",
]
