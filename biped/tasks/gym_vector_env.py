"""The foot-placement problem as a Gymnasium vector environment: N walks on one batch.

:class:`FootPlacementVectorEnv` is ``num_envs`` copies of
:class:`~biped.tasks.gym_env.FootPlacementEnv` (the same spaces, observations, rewards and
failures, its module's tables) whose robots step together, the physics of all in one
:class:`~biped.dynamics.batch_simulator.BatchSimulator` and their Turkey Walking in one
:class:`~biped.control.batch_turkey.BatchTurkeyWalking` call per control tick. One env step
still lasts from that env's touchdown to its next: :meth:`FootPlacementVectorEnv.step` applies
each env's action at its current touchdown and runs the batch until every env has reached its
next touchdown or ended; an env that arrives early is paused (its robot and its controller
exactly as they were, bit for bit) while the others walk on, and resumed from there at the next
step, without a reset. Make it as Gymnasium users do::

    import gymnasium
    envs = gymnasium.make_vec("biped.tasks.gym_env:biped/FootPlacement-v0", num_envs=8)

Autoreset is Gymnasium's default, next-step (``metadata["autoreset_mode"]``,
``AutoresetMode.NEXT_STEP``, https://farama.org/Vector-Autoreset-Mode): the step on which an
env terminates or is truncated returns its last observation; the next step resets it (its
action ignored) and returns the new episode's first observation, reward 0, not terminated and
not truncated, and the reset's info. ``reset(seed=s)`` seeds env i with ``s + i`` (a list seeds
each), as :class:`gymnasium.vector.SyncVectorEnv` does; ``options={"reset_mask": mask}`` resets
only those envs.

What each env sees is its own walk's, whatever ``num_envs`` and whatever the other envs do:
with ``physics="stack"`` (a :class:`~biped.dynamics.simulator_stack.SimulatorStack`, each
robot on its own single simulator) exactly what a :class:`FootPlacementEnv` of the same seed
and actions sees, bit for bit; on the batch (``physics="batch"``, the default and the fast
one) what the same env sees in a batch of one, bit for bit, and the single env's walk to the
batch simulator's round-off (:mod:`biped.dynamics.batch_simulator`).
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from biped.control.batch_turkey import BatchTurkeyWalking
from biped.control.placement import SwingParameters
from biped.control.turkey import TurkeyWalking
from biped.control.turkey3d import TurkeyWalking3D
from biped.dynamics.simulator import SimulationDiverged
from biped.dynamics.simulator_stack import SimulatorStack
from biped.tasks.batch_walk import PHYSICS, SlotPushes, slot_reason
from biped.tasks.conditions import TrialConditions
from biped.tasks.failure import Failure, MeanSpeed
from biped.tasks.gym_env import AgentPlacement, AgentPlacement3D, FootPlacementEnv
from biped.tasks.starts import Start
from biped.tasks.twrl import CHECK_EVERY_TICKS
from biped.tasks.twrl_config import TWRLConfig
from biped.validation import check_whole_number

#: The most envs of one vector env (a batch's robots).
MAX_ENVS = 100_000


class _Walk:
    """One env's episode: its generator, start, checks, mean speeds, controller and clock."""

    def __init__(self, env: FootPlacementEnv, controller_3d: TurkeyWalking3D | None) -> None:
        task = env.task
        period_s = task.sim.control_period_s
        self.np_random: np.random.Generator | None = None
        self.check = task.new_check(task.sim.terrain)
        self.mean_speed = MeanSpeed(env.config.speed_averaging_s, period_s)
        self.lateral = MeanSpeed(env.config.speed_averaging_s, period_s) if env.spatial else None
        self.controller_3d = controller_3d
        self.controller: TurkeyWalking | TurkeyWalking3D | None = None
        self.policy: AgentPlacement | AgentPlacement3D | None = None
        self.start: Start | None = None
        self.conditions: TrialConditions | None = None
        self.tick = 0
        self.steps_seen, self.last_touchdown_s = 0, 0.0
        self.steps_before = 0


class FootPlacementVectorEnv(VectorEnv):
    """``num_envs`` foot-placement walks stepped on one batch (see the module).

    Parameters
    ----------
    num_envs : int
        N, in [1, :data:`MAX_ENVS`].
    config : TWRLConfig, optional
        The task, as for :class:`~biped.tasks.gym_env.FootPlacementEnv`.
    physics : str
        ``"batch"`` (one BatchSimulator, the default) or ``"stack"`` (single simulators, each
        env bit for bit the single env's).
    **changes
        Fields of :class:`~biped.tasks.twrl_config.TWRLConfig` to change (``robot="m2"``: the
        3D robot), as for the single env.

    Attributes
    ----------
    env : FootPlacementEnv
        The single env whose spaces, task and action and observation rules every env shares
        (it is not stepped).
    """

    metadata: dict[str, Any] = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int,
        config: TWRLConfig | None = None,
        physics: str = "batch",
        **changes: Any,
    ) -> None:
        n = check_whole_number(num_envs, "num_envs", 1, MAX_ENVS)
        if physics not in PHYSICS:
            raise ValueError(f"physics must be one of {', '.join(PHYSICS)}, got {physics!r}")
        self.env = FootPlacementEnv(config, **changes)
        task = self.env.task
        if task.config.engine != "ours":
            raise ValueError(
                f"a vector env walks on engine 'ours', not TWRLConfig.engine = "
                f"{task.config.engine!r}"
            )
        self.config = self.env.config
        self.num_envs = n
        self.physics = physics
        self.single_observation_space = self.env.observation_space
        self.single_action_space = self.env.action_space
        self.observation_space = batch_space(self.single_observation_space, n)
        self.action_space = batch_space(self.single_action_space, n)
        single = task.sim
        options = {"dt_s": single.dt_s, "control_period_s": single.control_period_s}
        if physics == "batch":
            from biped.dynamics.batch_simulator import BatchSimulator

            self.sim = BatchSimulator(task.robot, n, single.terrain, single.contact, **options)
        else:
            self.sim = SimulatorStack(
                task.robot, n, single.terrain, contact=single.contact, **options
            )
        self.controllers = BatchTurkeyWalking(task.robot, n)
        self._period_s = single.control_period_s
        self._n_ticks = int(round(self.config.success_walk_s / self._period_s))
        self._walks = [
            _Walk(
                self.env,
                TurkeyWalking3D(task.robot, task.params, control_period_s=self._period_s)
                if self.env.spatial
                else None,
            )
            for _ in range(n)
        ]
        self._started = False
        self._autoreset = np.zeros(n, dtype=bool)
        self._observations = np.zeros(self.observation_space.shape)
        for slot in range(n):
            self.sim.pause(slot)  # nothing walks before its env's reset and first action

    # -- reset ------------------------------------------------------------------------------------

    def reset(
        self,
        *,
        seed: int | list[int | None] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """New walks of every env (or, with ``options["reset_mask"]``, of those envs); see
        the module for the seeds."""
        n = self.num_envs
        if seed is None:
            seeds: list[int | None] = [None] * n
        elif isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            seeds = [int(seed) + i for i in range(n)]
        else:
            seeds = list(seed)
            if len(seeds) != n:
                raise ValueError(f"seed must be None, an int or {n} seeds, got {len(seeds)}")
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        if mask is None:
            mask = np.ones(n, dtype=bool)
        else:
            mask = np.asarray(mask)
            if mask.shape != (n,) or mask.dtype != np.bool_ or not mask.any():
                raise ValueError(
                    f"options['reset_mask'] must be {n} booleans with at least one True, got "
                    f"{mask!r}"
                )
            if not self._started:
                raise gymnasium.error.ResetNeeded("the first reset() resets every env")
        infos: dict[str, Any] = {}
        for slot in np.flatnonzero(mask).tolist():
            self._observations[slot], info = self._reset_walk(slot, seeds[slot])
            infos = self._add_info(infos, info, slot)
        self._autoreset[mask] = False
        self._started = True
        return self._observations.copy(), infos

    def _reset_walk(self, slot: int, seed: int | None) -> tuple[np.ndarray, dict[str, Any]]:
        """:meth:`FootPlacementEnv.reset` of env ``slot``: its conditions drawn from its own
        generator, its robot put at the start (then paused until its first action)."""
        walk = self._walks[slot]
        if seed is not None or walk.np_random is None:
            walk.np_random, _ = seeding.np_random(seed)
        task = self.env.task
        conditions = task.conditions(walk.np_random)  # start, ground, pushes
        start = conditions.start
        walk.check.terrain = conditions.terrain
        sensors = self.sim.reset(slot, start.q, start.v, terrain=conditions.terrain)
        walk.mean_speed.reset(float(sensors.q[0]), start.speed_mps)
        if walk.lateral is not None:
            walk.lateral.reset(float(sensors.q[1]), float(start.v[1]))
        pushes = SlotPushes(self.sim, slot)
        for push in conditions.pushes:
            push.apply(pushes)
        self.sim.pause(slot)
        self.controllers.detach(slot)
        walk.start = start
        walk.conditions = conditions
        walk.controller = walk.policy = None
        walk.tick = 0
        walk.steps_seen, walk.last_touchdown_s = 0, 0.0
        info = {"posture": start.posture, "start_speed_mps": start.speed_mps}
        return self.env.start_observation(start), info

    # -- step -------------------------------------------------------------------------------------

    def step(
        self, actions: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Each env's action at its touchdown, then the batch walked until every env has
        reached its next touchdown or ended (an env due for its autoreset is reset instead).

        Raises
        ------
        gymnasium.error.ResetNeeded
            Before the first :meth:`reset`.
        ValueError
            If ``actions`` is not ``action_space.shape`` finite numbers (nothing is changed).
        """
        if not self._started:
            raise gymnasium.error.ResetNeeded("call reset() before step()")
        n = self.num_envs
        try:
            a = np.asarray(actions, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"actions must be numbers, got {actions!r}") from None
        if a.shape != self.action_space.shape:
            raise ValueError(
                f"actions must have shape {self.action_space.shape} (num_envs, the single "
                f"action), got {a.shape}"
            )
        walking = np.flatnonzero(~self._autoreset).tolist()
        swings = {slot: self.env.swing_of(a[slot]) for slot in walking}  # all checked first
        rewards = np.zeros(n)
        terminated = np.zeros(n, dtype=bool)
        truncated = np.zeros(n, dtype=bool)
        infos: dict[str, Any] = {}
        for slot in np.flatnonzero(self._autoreset).tolist():
            self._observations[slot], info = self._reset_walk(slot, None)
            infos = self._add_info(infos, info, slot)
        for slot, (swing, outward_m) in swings.items():
            self._place(slot, swing, outward_m)
        ended = self._walk_to_touchdowns(walking)
        for slot in walking:
            failure, truncated[slot] = ended[slot]
            walk = self._walks[slot]
            self._observations[slot], rewards[slot], info = self.env.outcome(
                walk.policy.touchdown, walk.start, failure, walk.tick, walk.controller.steps
            )
            terminated[slot] = failure is not None
            infos = self._add_info(infos, info, slot)
        self._autoreset = terminated | truncated
        return self._observations.copy(), rewards, terminated, truncated, infos

    def _place(self, slot: int, swing: SwingParameters, outward_m: float) -> None:
        """Env ``slot``'s swing, as :meth:`FootPlacementEnv.step` sets it: at its first step
        its policy made and its controller built (a 3D robot's: its own), reset and put in the
        batch; at a later one the policy's next swing set."""
        walk = self._walks[slot]
        if walk.controller is not None:
            walk.policy.act(swing, outward_m, walk.controller)
            return
        walk.policy = self.env.new_policy(swing, outward_m)
        controller = self.env.start_walk(
            walk.policy, walk.conditions, walk.np_random, walk.controller_3d
        )
        if self.env.spatial:
            walk.check.reset_measures()
        walk.controller = controller
        self.controllers.attach(slot, controller)
        self.controllers.pause(slot)

    def _walk_to_touchdowns(self, slots: list[int]) -> dict[int, tuple[Failure | None, bool]]:
        """:meth:`FootPlacementEnv._walk_to_touchdown` of every env of ``slots`` at once, each
        paused as it ends; (failure, truncated) by env."""
        ended: dict[int, tuple[Failure | None, bool]] = {}
        running = []
        for slot in slots:
            walk = self._walks[slot]
            if walk.tick >= self._n_ticks:
                ended[slot] = None, True
                continue
            walk.steps_before = walk.controller.steps
            self.sim.resume(slot)
            self.controllers.resume(slot)
            running.append(slot)
        period, n_ticks, walks = self._period_s, self._n_ticks, self._walks
        ticks = np.zeros(self.num_envs, dtype=np.int64)
        while running:
            for slot in running:
                ticks[slot] = walks[slot].tick
            sensors = self.sim.batch_sensors
            tau = self.controllers.control(
                ticks * period, sensors.q, sensors.v, sensors.point_force_n
            )
            for slot in running:
                walks[slot].tick += 1
            diverged: dict[int, str] = {}
            try:
                self.sim.step(tau)
            except SimulationDiverged as exc:
                errors = getattr(exc, "errors", {})
                for slot in exc.slots:
                    reason = errors[slot].reason if slot in errors else slot_reason(exc, slot)
                    diverged[slot] = reason
            q = self.sim.batch_sensors.q
            still = []
            for slot in running:
                walk = walks[slot]
                if slot in diverged:
                    outcome = Failure("fall", f"simulation diverged: {diverged[slot]}"), False
                else:
                    outcome = self._after_tick(slot, walk, q, period, n_ticks)
                if outcome is None:
                    still.append(slot)
                    continue
                ended[slot] = outcome
                self.sim.pause(slot)
                self.controllers.pause(slot)
            running = still
        return ended

    def _after_tick(
        self, slot: int, walk: _Walk, q: np.ndarray, period_s: float, n_ticks: int
    ) -> tuple[Failure | None, bool] | None:
        """The single env's checks after a tick of env ``slot``, in its order: the mean speed,
        the lateral one, the periodic checks (when due: after the tick of index 0, 10, 20...,
        the last touchdown's time kept as learning's walk keeps it), the touchdown, the walk's
        time; None: walk on."""
        check = walk.check
        t = walk.tick * period_s
        speed = walk.mean_speed.update(q[slot, 0])
        if not check.low_mps < speed < check.high_mps:
            return check.speed(speed), False
        if walk.lateral is not None:
            vy = walk.lateral.update(q[slot, 1])
            if not check.lateral_low_mps < vy < check.lateral_high_mps:
                return check.lateral_speed(vy), False
        if (walk.tick - 1) % CHECK_EVERY_TICKS == 0:  # the tick just walked, by its index
            if walk.controller.steps != walk.steps_seen:
                walk.steps_seen, walk.last_touchdown_s = walk.controller.steps, t
            failure = check.periodic(self.sim.sensors(slot), t, walk.last_touchdown_s)
            if failure is not None:
                return failure, False
        if walk.controller.steps != walk.steps_before:
            return None, False
        if walk.tick >= n_ticks:
            return None, True
        return None


__all__ = ["MAX_ENVS", "FootPlacementVectorEnv"]
