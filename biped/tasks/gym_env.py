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
ground, a stall) and is truncated after ``success_walk_s`` of walking. The failures are checked
on learning's ticks (the speeds after every tick, the rest after the ticks of index 0, 10,
20...), so a walk fails at the tick learning and ``biped evaluate`` fail it. ``gymnasium`` is an
optional dependency (the ``gym`` extra)::

    import gymnasium
    env = gymnasium.make("biped.tasks.gym_env:biped/FootPlacement-v0")

and ``gymnasium.make_vec`` of the id gives its vector form, N walks on one batch simulator
(:mod:`biped.tasks.gym_vector_env`).

A 3D robot (``robot="m2"``) walks its own learning task (:func:`~biped.tasks.twrl_config.
task_defaults`: sideways pushes up to 5 N s) under 3D Turkey Walking, and the agent places the
foot in both planes at once, the joint action of ``learn_planes`` "joint" (whatever the config's
``learn_planes`` says):

=============  ==================================================================  ==========
space          components                                                          unit
=============  ==================================================================  ==========
observation    the sagittal three, then the lateral hip speed towards the swing    m/s, m, m,
               side v_hip_y+ and the landed ankle towards the swing side of the    m/s, m
               hip d_ha_y+ (:mod:`biped.tasks.frontal`; the body roll last with    (rad)
               ``frontal_roll_state``)
action         the sagittal part as above, then the swing ankle's lateral end       m, (s), m
               outward of the body origin, clipped to ``lateral_range_m``
=============  ==================================================================  ==========

Its failures add the 3D robot's: the body rolled or pitched past ``max_tilt_rad``, the mean
lateral speed out of ``lateral_speed_window_mps``. One step is one touchdown as the learning
task counts them; when a leg leaves support without a step of the other (the controller decides
again, for the other leg), the agent's last action holds, on that leg's side. A 3D robot's
``learn_planes`` must be "both" or "joint" (the agent places the foot in both planes; "sagittal"
and "frontal", which leave a plane to a rule, are refused).

Residual actions are honoured as learning honours them. With ``action_base = "raibert"`` the
end-position component is a correction (``correction_range_m``'s low..high, m) added to the
``raibert`` preset's end at the touchdown, its summed speed error included and the sum clipped
to ``end_range_m``'s low..high: on Spring Flamingo by
:meth:`~biped.tasks.actions.ActionSet.swing_for` with the walk's own base
(:meth:`~biped.tasks.actions.ActionSet.new_base`, reset at every walk's first decision), the
path :meth:`~biped.tasks.actions.ActionSet.swing` of a learned action takes; on M2, added to the
3D preset's sagittal end followed through the swing. With ``action_base =
"raibert-clipped"`` the correction is added after the preset's own clip; with
``"raibert-capped"`` (Spring Flamingo) the end-position component is a reach cap (within
``end_range_m``'s low..high, m) on the preset's end, by the same path. With
``lateral_action_base = "m2-reference"`` (M2) the lateral component is an outward correction
(``lateral_correction_range_m``) of the reference rule's end, followed. M2's corrections go
through the learning task's own placement (:func:`~biped.tasks.planes.plane_placement` of
"both"). A zero correction at every step walks the base preset's walk, touchdown for touchdown
to the bit (``biped evaluate --policy raibert``'s; M2's ``m2-reference``). The controller is
built as learning builds it (:meth:`~biped.tasks.twrl.WalkingTask.plan_episode`), so
``controller_terrain_knowledge`` reaches its tick too.

Every field of :class:`~biped.tasks.twrl_config.TWRLConfig` is in one of three lists:
:data:`HONOURED_FIELDS` (the robot, engine, controller, starts, ground, pushes, failure checks,
episode length and the action's ranges and bases), :data:`REFUSED_FIELDS` (refused by name
unless at the value the env can honour: no speed commands, the "seed" reward, no terrain
knowledge in the state, a 3D robot's ``learn_planes`` "both" or "joint"; with them the fields
only they read) and :data:`LEARNER_FIELDS` (the learner's and the run's settings, the outside
agent's business: not read). A grid's step is not read either: the action is continuous,
within the grid's low..high.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from biped.control.placement import SwingParameters, TouchdownState
from biped.control.turkey import TurkeyWalking
from biped.control.turkey3d import TurkeyWalking3D
from biped.dynamics.simulator import SimulationDiverged
from biped.tasks.actions import ActionSet
from biped.tasks.conditions import TrialConditions
from biped.tasks.failure import Failure
from biped.tasks.frontal import swing_side
from biped.tasks.observation import Observation, reward
from biped.tasks.planes import FollowingPlanePlacement, joint_observer, plane_placement
from biped.tasks.starts import Start
from biped.tasks.twrl import CHECK_EVERY_TICKS, WalkingTask
from biped.tasks.twrl_config import TWRLConfig, is_3d, task_defaults

ENV_ID = "biped/FootPlacement-v0"

#: The TWRLConfig fields the env honours as learning does.
HONOURED_FIELDS = (
    "robot", "robot_params", "engine",
    # the controller's
    "ankle_control", "ankle_gain_nms_per_m", "desired_speed_mps", "controller_terrain_knowledge",
    # the starts, the ground, the pushes
    "random_start", "start_speed_mps", "random_speed_range_mps", "start_sway_mps",
    "random_sway_range_mps", "terrain", "pushes_max_ns", "push_interval_s",
    "lateral_pushes_max_ns",
    # the failure checks and the episode's length
    "max_step_interval_s", "min_hip_height_m", "speed_window_mps", "speed_averaging_s",
    "lateral_speed_window_mps", "max_tilt_rad", "success_walk_s",
    # the action and the observation
    "learn", "end_range_m", "swing_time_range_s", "fixed_end_m", "fixed_swing_time_s",
    "action_base", "correction_range_m", "lateral_range_m", "lateral_action_base",
    "lateral_correction_range_m", "frontal_roll_state",
)  # fmt: skip
#: The fields the env refuses by name unless at a value it can honour (see the module), and
#: those only a refused value reads (the commands' interval, the speed reward's weight).
REFUSED_FIELDS = (
    "speed_command_mps", "speed_command_interval_s", "reward", "speed_error_weight_per_mps",
    "terrain_knowledge", "learn_planes",
)  # fmt: skip
#: The learner's and the run's settings: an outside agent's business, not read by the env.
LEARNER_FIELDS = (
    "approximator", "state_lower", "state_upper", "table_cells", "cmac_tile_width",
    "cmac_tilings", "grbf_centres", "slope_tile_width_rad", "frontal_state_lower",
    "frontal_state_upper", "frontal_table_cells", "frontal_cmac_tile_width",
    "frontal_grbf_centres", "alpha", "gamma", "epsilon", "trace_decay", "initial_value",
    "init_agent", "max_trials", "success_trials", "validation_courses", "validation_min_success",
    "validation_terrains", "blame_by_plane", "sagittal_learns_frontal_failures",
)  # fmt: skip

#: Bound of the observed hip speed (m/s): far outside the failure window of -0.1..1.3 m/s.
MAX_SPEED_MPS = 10.0


class AgentPlacement:
    """A placement policy whose choices come from outside: it records each touchdown.

    The controller asks at a touchdown; the swing it returns is latched only at the next
    toe-off, so the environment hands the agent's choice over right after the touchdown
    (:meth:`act`); the first action is there before the walk's first decision. With a residual
    action set (``TWRLConfig.action_base`` "raibert") the agent's end position is a correction,
    turned into the swing as learning turns its actions into swings: by
    :meth:`~biped.tasks.actions.ActionSet.swing_for` at the touchdown with this walk's own base
    (:meth:`~biped.tasks.actions.ActionSet.new_base`, its summed speed error forgotten at the
    walk's first decision), once per touchdown.

    Parameters
    ----------
    first : SwingParameters
        The agent's first action: the end position (or with a base its correction, m) and the
        swing time.
    actions : ActionSet, optional
        The task's action set (only a residual one is read).
    """

    def __init__(self, first: SwingParameters, actions: ActionSet | None = None) -> None:
        self.actions = actions if actions is not None and actions.residual else None
        self.base = self.actions.new_base() if self.actions is not None else None
        self.action = first
        #: The swing of the last decision (None until the walk's first).
        self.swing: SwingParameters | None = None
        self.touchdown: TouchdownState | None = None

    @property
    def placement(self) -> AgentPlacement:
        """What the controller is given: this policy."""
        return self

    def reset(self) -> None:
        """A new walk (the controller's first decision): the base forgets its summed error."""
        if self.base is not None:
            self.base.reset()

    def choose(self, state: TouchdownState) -> SwingParameters:
        self.touchdown = state
        if self.swing is None:  # the walk's first decision: the first action was waiting
            self.swing = self._swing_at(state)
        return self.swing

    def act(self, action: SwingParameters, outward_m: float, controller: TurkeyWalking) -> None:
        """The agent's ``action`` at the last touchdown, made ``controller``'s next swing
        (``outward_m`` is a 3D robot's, unused)."""
        self.action = action
        self.swing = self._swing_at(self.touchdown)
        controller.swing_params = self.swing

    def _swing_at(self, state: TouchdownState) -> SwingParameters:
        if self.actions is None:
            return self.action
        a = self.action
        return self.actions.swing_for(a.end_ahead_of_hip_m, a.swing_time_s, state, self.base)


class AgentPlacement3D:
    """:class:`AgentPlacement` of a 3D robot: the agent's lateral end is outward of the body
    origin, turned into the world's frame on the side of the leg about to swing.

    With an action base in either plane (``TWRLConfig.action_base`` "raibert",
    ``lateral_action_base`` "m2-reference") the controller is given instead the learning
    task's own placement of two agents (:func:`~biped.tasks.planes.plane_placement` of
    ``learn_planes`` "both", a :class:`~biped.tasks.planes.FollowingPlanePlacement` with the
    bases), whose two agents hand out this agent's last action: its corrections are added to
    the base rules' ends, followed through the swing, exactly as a learned agent's are; after a
    touchdown the agent's new action is the placement's decision there once more
    (:meth:`~biped.tasks.planes.FollowingPlanePlacement.revise`).
    """

    def __init__(
        self, first: SwingParameters, outward_m: float, config: TWRLConfig | None = None
    ) -> None:
        self.sagittal = first
        self.outward_m = outward_m
        self.touchdown: TouchdownState | None = None
        bases = (
            ("none", "none") if config is None else (config.action_base, config.lateral_action_base)
        )
        if bases != ("none", "none"):
            parts = (_HeldPart(self, sagittal=True), _HeldPart(self, sagittal=False))
            self.placement: AgentPlacement3D | FollowingPlanePlacement = plane_placement(
                "both",
                parts,
                action_base=bases[0],
                lateral_action_base=bases[1],
            )
        else:
            self.placement = self

    def swing_for(self, state: TouchdownState) -> SwingParameters:
        """The held action as the swing of the leg that swings next after ``state``."""
        return replace(self.sagittal, end_left_of_hip_m=swing_side(state) * self.outward_m)

    def choose(self, state: TouchdownState) -> SwingParameters:
        self.touchdown = state
        return self.swing_for(state)

    def act(self, action: SwingParameters, outward_m: float, controller: TurkeyWalking3D) -> None:
        """The agent's ``action`` and lateral end (or outward correction) ``outward_m`` at
        the last touchdown, made ``controller``'s next swing."""
        self.sagittal, self.outward_m = action, outward_m
        if self.placement is self:
            controller.swing_params = self.swing_for(self.touchdown)
        else:
            controller.swing_params = self.placement.revise(self.touchdown)


class _HeldPart:
    """One plane's agent of :class:`AgentPlacement3D`'s placement with bases: the outside
    agent's last action in its plane (the sagittal part records the decision's state)."""

    def __init__(self, owner: AgentPlacement3D, sagittal: bool) -> None:
        self.owner = owner
        self.sagittal = sagittal

    def choose(self, state: TouchdownState) -> SwingParameters:
        if self.sagittal:
            self.owner.touchdown = state
            return self.owner.sagittal
        return self.owner.swing_for(state)


class FootPlacementEnv(gymnasium.Env):
    """Turkey Walking whose foot placement an agent chooses (see the module docstring).

    Parameters
    ----------
    config : TWRLConfig, optional
        The task (robot, start, ranges, failure thresholds); otherwise the learning task of
        ``changes["robot"]`` (Spring Flamingo by default), :func:`~biped.tasks.twrl_config.
        task_defaults`.
    **changes
        Fields of :class:`~biped.tasks.twrl_config.TWRLConfig` to change (``robot="m2"``: the
        3D robot, its action in both planes; see the module).
    """

    metadata: dict[str, Any] = {"render_modes": []}

    def __init__(self, config: TWRLConfig | None = None, **changes: Any) -> None:
        if config is None:
            # A robot's own learning task (a 3D robot's has sideways pushes), then the changes.
            base = task_defaults(changes.pop("robot", TWRLConfig.robot))
        else:
            base = config
        self.config = base.replace(**changes) if changes else base
        c = self.config
        refused = [
            f"TWRLConfig.{name} = {getattr(c, name)!r}"
            for name, fine in (
                ("speed_command_mps", not c.speed_command_mps),
                ("reward", c.reward == "seed"),
                ("terrain_knowledge", c.terrain_knowledge == "none"),
            )
            if not fine
        ]
        if refused:
            raise ValueError(
                f"FootPlacementEnv refuses {', '.join(refused)}: it observes the seed's three "
                "state numbers and returns the seed's reward: give it no speed_command_mps, "
                "reward = 'seed' and terrain_knowledge = 'none' (terrain and pushes are fine)"
            )
        if is_3d(c.robot) and c.learn_planes not in ("both", "joint"):
            raise ValueError(
                f"FootPlacementEnv refuses TWRLConfig.learn_planes = {c.learn_planes!r}: a 3D "
                "robot's agent places the foot in both planes at every step (learn_planes "
                "'both' or 'joint'), none of them is left to a rule"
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
        #: A 3D robot: the agent's last action component is the lateral end (m, outward).
        self.spatial = self.task.spatial
        low, high = self._low, self._high
        if self.spatial:
            lateral = self.task.frontal_actions.outward_m
            low, high = np.append(low, min(lateral)), np.append(high, max(lateral))
        self.action_space = spaces.Box(low, high, dtype=np.float64)
        # Bounds no observation can leave: the speed window's failure ends the episode long
        # before 10 m/s, and a foot is never farther from the hip than the leg is long.
        leg_m = self.task.robot.spec.thigh_length_m + self.task.robot.spec.shin_length_m
        bound = [MAX_SPEED_MPS, leg_m, 2.0 * leg_m]
        if self.spatial:
            # The roll, when observed, is within the fall check's tilt limit (< pi / 2).
            bound += [MAX_SPEED_MPS, leg_m] + [np.pi / 2.0] * c.frontal_roll_state
            self._observe = joint_observer(c.frontal_roll_state)
        self.observation_space = spaces.Box(-np.array(bound), np.array(bound), dtype=np.float64)
        self._controller: TurkeyWalking | None = None
        self._needs_reset = True

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """A new walk from the task's start; the first action sets the first swing."""
        super().reset(seed=seed)
        conditions = self.task.conditions(self.np_random)  # start, ground, pushes
        self._conditions = conditions
        self._start = conditions.start
        self._sensors = self.task.begin(conditions)
        self._controller = None
        self._tick = 0
        self._steps_seen, self._last_touchdown_s = 0, 0.0
        self._needs_reset = False
        info = {"posture": self._start.posture, "start_speed_mps": self._start.speed_mps}
        return self.start_observation(self._start), info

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
        swing, outward_m = self.swing_of(action)
        if self._controller is None:
            self._policy = self.new_policy(swing, outward_m)
            self._controller = self.start_walk(
                self._policy,
                self._conditions,
                self.np_random,
                self.task.controller_3d if self.spatial else None,
            )
            if self.spatial:
                self.task.check.reset_measures()
        else:
            self._policy.act(swing, outward_m, self._controller)
        failure, truncated = self._walk_to_touchdown()
        obs, r, info = self.outcome(
            self._policy.touchdown, self._start, failure, self._tick, self._controller.steps
        )
        self._needs_reset = failure is not None or truncated
        return obs, r, failure is not None, truncated, info

    def swing_of(self, action: np.ndarray) -> tuple[SwingParameters, float]:
        """The swing an ``action`` asks for, clipped to the action space, and (a 3D robot)
        its lateral end outward of the body origin (m; NaN for a planar robot).

        Raises
        ------
        ValueError
            If the action is not ``action_space.shape`` finite numbers.
        """
        try:
            a = np.asarray(action, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"action must be numbers, got {action!r}") from None
        n = self.action_space.shape[0]
        if a.size != n or not np.all(np.isfinite(a)):
            raise ValueError(
                f"action must be {n} finite number(s) of shape "
                f"{self.action_space.shape}, got {np.array2string(a)} of shape {a.shape}"
            )
        a = np.clip(a.reshape(n), self.action_space.low, self.action_space.high)
        params = self._fixed.copy()
        params[self._learned] = a[: self._learned.size]
        swing = SwingParameters(float(params[0]), float(params[1]))
        return swing, float(a[-1]) if self.spatial else math.nan

    def start_observation(self, start: Start) -> np.ndarray:
        """The ``start`` of a walk as the agent's first state (a 3D robot's: its synthetic
        touchdown)."""
        if self.spatial:
            return self._observe(self.task.start_touchdown(start, self.task.params))
        return start.observation().vector()

    def outcome(
        self,
        touchdown: TouchdownState | None,
        start: Start,
        failure: Failure | None,
        tick: int,
        steps: int,
    ) -> tuple[np.ndarray, float, dict[str, Any]]:
        """The observation, reward and info of a step that ended at ``touchdown`` (None: none
        yet, the start's state) or ``failure``, ``tick`` control periods and ``steps`` steps
        into the walk."""
        if touchdown is None:
            obs = self.start_observation(start)
        elif self.spatial:
            obs = self._observe(touchdown)
        else:
            obs = Observation.from_touchdown(touchdown).vector()
        r, terms = reward(failure.kind if failure else None)
        info = {
            "reward_terms": terms,
            "walk_s": tick * self.task.sim.control_period_s,
            "steps": steps,
            "failure": failure.reason if failure else "",
        }
        return obs, r, info

    def new_policy(
        self, swing: SwingParameters, outward_m: float
    ) -> AgentPlacement | AgentPlacement3D:
        """A walk's agent placement, its first action ``swing`` (and a 3D robot's lateral end
        ``outward_m``), with its own base when the config's actions are corrections."""
        if self.spatial:
            return AgentPlacement3D(swing, outward_m, self.config)
        return AgentPlacement(swing, self.task.actions)

    def start_walk(
        self,
        policy: AgentPlacement | AgentPlacement3D,
        conditions: TrialConditions,
        rng: np.random.Generator,
        controller_3d: TurkeyWalking3D | None,
    ) -> TurkeyWalking | TurkeyWalking3D:
        """The controller of a walk in ``conditions`` by ``policy``, built as learning builds
        it (:meth:`~biped.tasks.twrl.WalkingTask.plan_episode`: the task's parameters, the
        controller's terrain knowledge; a 3D robot's is ``controller_3d``) and reset at the
        start: its first decision takes the policy's first action."""
        plan = self.task.plan_episode(
            policy.placement, rng, controller_3d=controller_3d, conditions=conditions
        )
        plan.controller.reset(0.0, first_swing=conditions.start.first_swing)
        return plan.controller

    def _walk_to_touchdown(self) -> tuple[Failure | None, bool]:
        """Tick until the next touchdown, a failure, or the end of the episode's time: the
        speeds checked after every tick, the periodic checks (body contact, posture, stall)
        after the ticks of index 0, 10, 20... of the walk (its times 1, 11, 21... control
        periods), those of learning's walk (:meth:`~biped.tasks.twrl.WalkingTask.run_episode`)
        and ``biped evaluate``'s, so a walk fails at the same tick; on a touchdown tick the
        checks run before the step ends."""
        period = self.task.sim.control_period_s
        n_ticks = int(round(self.config.success_walk_s / period))
        check = self.task.check
        control, step = self._controller.control, self.task.sim.step
        sensors = self._sensors
        steps_before = self._controller.steps
        lateral = self.task.mean_lateral_speed
        while self._tick < n_ticks:
            tau = control(self._tick * period, sensors.q, sensors.v, sensors.point_force_n)
            due = self._tick % CHECK_EVERY_TICKS == 0  # the learning walk's ticks 0, 10, 20...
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
            if lateral is not None:
                vy = lateral.update(sensors.q[1])
                if not check.lateral_low_mps < vy < check.lateral_high_mps:
                    return check.lateral_speed(vy), False
            if due:
                failure = self._periodic(sensors, t)
                if failure is not None:
                    return failure, False
            if self._controller.steps != steps_before:
                return None, False
        return None, True

    def _periodic(self, sensors, t_s: float) -> Failure | None:
        """The periodic checks at a due tick ending at ``t_s``, the last touchdown's time kept
        as the learning walk keeps it (that of the first due tick at or after it)."""
        if self._controller.steps != self._steps_seen:
            self._steps_seen, self._last_touchdown_s = self._controller.steps, t_s
        return self.task.check.periodic(sensors, t_s, self._last_touchdown_s)


def register() -> None:
    """Register :data:`ENV_ID` with Gymnasium (done on import of this module): ``make`` gives
    a :class:`FootPlacementEnv`, ``make_vec`` a
    :class:`~biped.tasks.gym_vector_env.FootPlacementVectorEnv` (its robots on one batch)."""
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(
            id=ENV_ID,
            entry_point=FootPlacementEnv,
            vector_entry_point="biped.tasks.gym_vector_env:FootPlacementVectorEnv",
        )


register()
