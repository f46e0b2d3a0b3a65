"""The foot-placement problem as a Gymnasium environment, for trying other learners on it.

One environment step is one walking step: the agent chooses the swing parameters, the robot
walks under Turkey Walking until the next touchdown (or a failure), and the agent sees the
learner's state there.

=============  ==================================================================  ==========
space          components                                                          unit
=============  ==================================================================  ==========
observation    hip speed v_hip_x+, landed ankle ahead of the hip d_ha_x+,           m/s, m, m
               step length d_step+ (:data:`~biped.tasks.observation.STATE_NAMES`)
action         what the config's learn mode varies, clipped to its range: the      m, s
               swing end ahead of the hip, the swing time, or both (in that order)
reward         0 while the walk goes on, -1 on a failure, with its named terms in   -
               ``info["reward_terms"]``
=============  ==================================================================  ==========

An episode terminates on a failure (fall, speed out of -0.1..1.3 m/s, a body part on the
ground, a stall) and is truncated after ``success_walk_s`` of walking. ``gymnasium`` is an
optional dependency (the ``gym`` extra)::

    import gymnasium
    env = gymnasium.make("biped.tasks.gym_env:biped/FootPlacement-v0")
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from biped.control.placement import SwingParameters, TouchdownState
from biped.control.turkey import TurkeyWalking
from biped.dynamics.simulator import SimulationDiverged
from biped.tasks.failure import Failure
from biped.tasks.observation import Observation, reward
from biped.tasks.twrl import CHECK_EVERY_TICKS, WalkingTask
from biped.tasks.twrl_config import TWRLConfig

ENV_ID = "biped/FootPlacement-v0"

#: Bound of the observed hip speed (m/s): far outside the failure window of -0.1..1.3 m/s.
MAX_SPEED_MPS = 10.0


class _AgentPlacement:
    """A placement policy whose choices come from outside: it records each touchdown.

    The controller asks at a touchdown; the swing it returns is latched only at the next
    toe-off, so the environment can hand the agent's choice over right after the touchdown.
    """

    def __init__(self, first: SwingParameters) -> None:
        self.swing = first
        self.touchdown: TouchdownState | None = None

    def choose(self, state: TouchdownState) -> SwingParameters:
        self.touchdown = state
        return self.swing


class FootPlacementEnv(gymnasium.Env):
    """Turkey Walking whose foot placement an agent chooses (see the module docstring).

    Parameters
    ----------
    config : TWRLConfig, optional
        The task (robot, start, ranges, failure thresholds); the package's defaults otherwise.
    **changes
        Fields of :class:`~biped.tasks.twrl_config.TWRLConfig` to change.
    """

    metadata: dict[str, Any] = {"render_modes": []}

    def __init__(self, config: TWRLConfig | None = None, **changes: Any) -> None:
        base = config if config is not None else TWRLConfig()
        self.config = base.replace(**changes) if changes else base
        c = self.config
        if c.speed_command_mps or c.reward != "seed" or c.terrain_knowledge != "none":
            raise ValueError(
                "FootPlacementEnv observes the seed's three state numbers and returns the seed's "
                "reward: give it no speed_command_mps, reward = 'seed' and terrain_knowledge = "
                "'none' (terrain and pushes are fine)"
            )
        self.task = WalkingTask(self.config)
        actions = self.task.actions
        ranges = np.array(
            [
                [min(actions.end_positions_m), max(actions.end_positions_m)],
                [min(actions.swing_times_s), max(actions.swing_times_s)],
            ]
        )
        # The action holds only what the config's learn mode varies; the rest is held fixed.
        self._learned = np.flatnonzero(ranges[:, 1] > ranges[:, 0])
        if self._learned.size == 0:
            raise ValueError(
                "the config's action set is a single swing: there is nothing to choose"
            )
        self._fixed = ranges[:, 0].copy()
        self._low, self._high = ranges[self._learned, 0], ranges[self._learned, 1]
        self.action_space = spaces.Box(self._low, self._high, dtype=np.float64)
        # Bounds no observation can leave: the speed window's failure ends the episode long
        # before 10 m/s, and a foot is never farther from the hip than the leg is long.
        leg_m = self.task.robot.spec.thigh_length_m + self.task.robot.spec.shin_length_m
        bound = np.array([MAX_SPEED_MPS, leg_m, 2.0 * leg_m])
        self.observation_space = spaces.Box(-bound, bound, dtype=np.float64)
        self._controller: TurkeyWalking | None = None
        self._needs_reset = True

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """A new walk from the task's start; the first action sets the first swing."""
        super().reset(seed=seed)
        conditions = self.task.conditions(self.np_random)  # start, ground, pushes
        self._start = conditions.start
        self._sensors = self.task.begin(conditions)
        self._controller = None
        self._tick = 0
        self._last_touchdown_s = 0.0
        self._needs_reset = False
        info = {"posture": self._start.posture, "start_speed_mps": self._start.speed_mps}
        return self._start.observation().vector(), info

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Walk one step with the swing ``action`` (see the module's table).

        Raises
        ------
        gymnasium.error.ResetNeeded
            Before the first :meth:`reset`, and after an episode ended (terminated or
            truncated) until the next one.
        ValueError
            If the action is not ``action_space.shape`` finite numbers.
        """
        if self._needs_reset:
            raise gymnasium.error.ResetNeeded(
                "call reset() before step(): no episode is running (not started, or ended)"
            )
        try:
            a = np.asarray(action, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"action must be numbers, got {action!r}") from None
        if a.size != self._learned.size or not np.all(np.isfinite(a)):
            raise ValueError(
                f"action must be {self._learned.size} finite number(s) of shape "
                f"{self.action_space.shape}, got {np.array2string(a)} of shape {a.shape}"
            )
        a = a.reshape(self._learned.size)
        params = self._fixed.copy()
        params[self._learned] = np.clip(a, self._low, self._high)
        swing = SwingParameters(float(params[0]), float(params[1]))
        if self._controller is None:
            self._policy = _AgentPlacement(swing)
            self._controller = TurkeyWalking(
                self.task.robot,
                self.task.params,
                self._policy,
                control_period_s=self.task.sim.control_period_s,
            )
            self._controller.reset(0.0, first_swing=self._start.first_swing)
        else:
            self._policy.swing = swing
            self._controller.swing_params = swing
        failure, truncated = self._walk_to_touchdown()
        td = self._policy.touchdown
        obs = (
            Observation.from_touchdown(td).vector()
            if td is not None
            else self._start.observation().vector()
        )
        r, terms = reward(failure.kind if failure else None)
        info = {
            "reward_terms": terms,
            "walk_s": self._tick * self.task.sim.control_period_s,
            "steps": self._controller.steps,
            "failure": failure.reason if failure else "",
        }
        self._needs_reset = failure is not None or truncated
        return obs, r, failure is not None, truncated, info

    def _walk_to_touchdown(self) -> tuple[Failure | None, bool]:
        """Tick until the next touchdown, a failure, or the end of the episode's time."""
        period = self.task.sim.control_period_s
        n_ticks = int(round(self.config.success_walk_s / period))
        check = self.task.check
        control, step = self._controller.control, self.task.sim.step
        sensors = self._sensors
        steps_before = self._controller.steps
        while self._tick < n_ticks:
            tau = control(self._tick * period, sensors.q, sensors.v, sensors.point_force_n)
            self._tick += 1
            t = self._tick * period
            try:
                sensors = step(tau)
            except SimulationDiverged as exc:
                return Failure("fall", f"simulation diverged: {exc.reason}"), False
            self._sensors = sensors
            speed = self.task.mean_speed.update(sensors.q[0])
            if not check.low_mps < speed < check.high_mps:
                return check.speed(speed), False
            if self._controller.steps != steps_before:
                self._last_touchdown_s = t
                return None, False
            if self._tick % CHECK_EVERY_TICKS == 0:
                failure = check.periodic(sensors, t, self._last_touchdown_s)
                if failure is not None:
                    return failure, False
        return None, True


def register() -> None:
    """Register :data:`ENV_ID` with Gymnasium (done on import of this module)."""
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point=FootPlacementEnv)


register()
